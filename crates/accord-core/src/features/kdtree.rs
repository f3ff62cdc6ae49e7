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
        // an unsorted radius query, then a selection of the `max` nearest: cheaper than
        // kiddo's bounded-heap `nearest_n_within` for the ~100-point neighbourhoods FPFH uses
        let mut v: Vec<(u32, f64)> = self
            .tree
            .within_unsorted::<SquaredEuclidean>(q, r2)
            .into_iter()
            .map(|nn| (nn.item, nn.distance))
            .collect();
        // (distance, id) order: canonical whatever the tree's layout
        let key = |a: &(u32, f64), b: &(u32, f64)| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0));
        if let Some(m) = max {
            if m == 0 {
                return Vec::new();
            }
            if v.len() > m {
                v.select_nth_unstable_by(m - 1, key);
                v.truncate(m);
            }
        }
        v.sort_unstable_by(key);
        v
    }
}
