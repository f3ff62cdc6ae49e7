//! [`GraphFormat`]: the file formats, chosen by name, extension or content.

use super::lines::Tokens;
use std::fmt;
use std::path::Path;
use std::str::FromStr;
use thiserror::Error;

/// A graph file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GraphFormat {
    /// DIMACS clique/colouring format: `p edge N M`, `e u v` (1-based).
    Dimacs,
    /// MatrixMarket coordinate format: banner, `rows cols nnz`, `i j [value]` (1-based).
    MatrixMarket,
    /// Whitespace-separated `u v` lines (0-based), optional `n m` header line.
    EdgeList,
}

impl GraphFormat {
    /// Every format, in the order the sniffer tries them.
    pub const ALL: [GraphFormat; 3] = [
        GraphFormat::MatrixMarket,
        GraphFormat::Dimacs,
        GraphFormat::EdgeList,
    ];

    /// Short name: `"dimacs"`, `"mtx"` or `"edgelist"` (what [`FromStr`] accepts).
    pub fn name(self) -> &'static str {
        match self {
            GraphFormat::Dimacs => "dimacs",
            GraphFormat::MatrixMarket => "mtx",
            GraphFormat::EdgeList => "edgelist",
        }
    }

    /// The format a file name's extension stands for, ignoring a trailing `.gz`
    /// (case-insensitive), or `None` for an unknown or missing extension.
    ///
    /// # Example
    /// ```
    /// use accord_core::graph::GraphFormat;
    /// assert_eq!(GraphFormat::from_path("a/keller4.clq".as_ref()), Some(GraphFormat::Dimacs));
    /// assert_eq!(GraphFormat::from_path("web.TXT.gz".as_ref()), Some(GraphFormat::EdgeList));
    /// assert_eq!(GraphFormat::from_path("graph".as_ref()), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<GraphFormat> {
        let name = path.file_name()?.to_str()?.to_ascii_lowercase();
        let name = name.strip_suffix(".gz").unwrap_or(&name);
        let (_, ext) = name.rsplit_once('.')?;
        match ext {
            "clq" | "dimacs" | "col" => Some(GraphFormat::Dimacs),
            "mtx" => Some(GraphFormat::MatrixMarket),
            "txt" | "edges" | "el" | "tsv" | "edgelist" => Some(GraphFormat::EdgeList),
            _ => None,
        }
    }

    /// Guesses the format from the first bytes of the (decompressed) content: a
    /// `%%MatrixMarket` banner means MatrixMarket; otherwise the first line that is neither
    /// blank nor a `#`/`%` comment decides: `c`, `p` or `e` as its first field means DIMACS,
    /// anything else an edge list. Edge list is also the answer when nothing decides.
    pub fn sniff(head: &[u8]) -> GraphFormat {
        let head = head.strip_prefix(b"\xef\xbb\xbf").unwrap_or(head);
        const BANNER: &[u8] = b"%%matrixmarket";
        if head.len() >= BANNER.len() && head[..BANNER.len()].eq_ignore_ascii_case(BANNER) {
            return GraphFormat::MatrixMarket;
        }
        for line in head.split(|&b| b == b'\n') {
            match Tokens::new(line).next() {
                None => continue,
                Some([b'#' | b'%', ..]) => continue,
                Some(b"c" | b"p" | b"e") => return GraphFormat::Dimacs,
                Some(_) => return GraphFormat::EdgeList,
            }
        }
        GraphFormat::EdgeList
    }
}

impl fmt::Display for GraphFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A format name that [`GraphFormat::from_str`] does not know.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("unknown graph format {0:?}; choose one of dimacs, mtx, edgelist")]
pub struct UnknownFormat(pub String);

impl FromStr for GraphFormat {
    type Err = UnknownFormat;

    /// Accepts the [`GraphFormat::name`]s and the aliases `clq`, `matrixmarket`, `txt`,
    /// `edges` (case-insensitive).
    fn from_str(s: &str) -> Result<GraphFormat, UnknownFormat> {
        match s.to_ascii_lowercase().as_str() {
            "dimacs" | "clq" => Ok(GraphFormat::Dimacs),
            "mtx" | "matrixmarket" => Ok(GraphFormat::MatrixMarket),
            "edgelist" | "txt" | "edges" => Ok(GraphFormat::EdgeList),
            _ => Err(UnknownFormat(s.to_owned())),
        }
    }
}
