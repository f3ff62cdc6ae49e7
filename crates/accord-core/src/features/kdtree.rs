//! A thin wrapper of kiddo's immutable k-d tree over 3-D points.

use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use std::num::NonZeroUsize;

/// 3-D points indexed by `u32` ids, buckets of 32.
pub(crate) struct Tree3 {
    tree: ImmutableKdTree<f64, u32, 3, 32>,
}

impl Tree3 {
    pub fn new(points: &[[f64; 3]]) -> Tree3 {
        Tree3 {
            tree: ImmutableKdTree::new_from_slice(points),
        }
    }

    /// The `k` nearest points of `q` as `(index, squared distance)`, nearest first.
    pub fn knn(&self, q: &[f64; 3], k: usize) -> Vec<(u32, f64)> {
        let Some(k) = NonZeroUsize::new(k) else {
            return Vec::new();
        };
        self.tree
            .nearest_n::<SquaredEuclidean>(q, k)
            .into_iter()
            .map(|nn| (nn.item, nn.distance))
            .collect()
    }

    /// The points within `radius` of `q` (at most `max` of them, the nearest), nearest first.
    pub fn radius(&self, q: &[f64; 3], radius: f64, max: Option<usize>) -> Vec<(u32, f64)> {
        let r2 = radius * radius;
        let mut v: Vec<(u32, f64)> = match max.and_then(NonZeroUsize::new) {
            Some(m) => self
                .tree
                .nearest_n_within::<SquaredEuclidean>(q, r2, m, true)
                .into_iter()
                .map(|nn| (nn.item, nn.distance))
                .collect(),
            None => self
                .tree
                .within::<SquaredEuclidean>(q, r2)
                .into_iter()
                .map(|nn| (nn.item, nn.distance))
                .collect(),
        };
        // kiddo's ties are in tree order; sort by (distance, id) for a canonical order
        v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        v
    }
}
