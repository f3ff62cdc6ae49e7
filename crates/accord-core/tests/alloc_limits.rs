//! Allocations a graph cannot get are errors, not aborts. This file is its own test binary
//! because it caps the address space of the whole process (8 GiB, `RLIMIT_AS`), so that the
//! outcome does not depend on how much memory the machine has.

use accord_core::graph::{read_graph_from_reader, Graph, GraphError, ReadError};

#[cfg(target_os = "linux")]
fn cap_address_space(bytes: u64) {
    #[repr(C)]
    struct Rlimit {
        cur: u64,
        max: u64,
    }
    extern "C" {
        fn setrlimit(resource: i32, rlim: *const Rlimit) -> i32;
    }
    const RLIMIT_AS: i32 = 9;
    let limit = Rlimit {
        cur: bytes,
        max: bytes,
    };
    // SAFETY: setrlimit reads one rlimit struct through a valid pointer.
    let rc = unsafe { setrlimit(RLIMIT_AS, &limit) };
    assert_eq!(rc, 0, "setrlimit failed");
}

#[cfg(target_os = "linux")]
#[test]
fn graphs_too_large_for_memory_are_typed_errors() {
    cap_address_space(8 << 30);
    // 4e9 vertices: 32 GB of offsets.
    let e = Graph::from_edges(4_000_000_000, []).unwrap_err();
    assert!(matches!(e, GraphError::TooLarge { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("not enough memory for the vertex offsets"),
        "{e}"
    );
    let e = Graph::empty(4_000_000_000).unwrap_err();
    assert!(matches!(e, GraphError::TooLarge { .. }), "{e}");
    // More than u32 ids can name: refused before any allocation.
    assert!(matches!(
        Graph::from_edges(5_000_000_000, []),
        Err(GraphError::TooManyVertices { .. })
    ));
    // The readers' own rule keeps files far below the cap: the 4 M isolated vertices a
    // header may declare without edges cost 32 MB and read fine under it.
    let ok = read_graph_from_reader(&b"p edge 4194304 0\n"[..], None, "iso.clq").unwrap();
    assert_eq!(ok.graph.n(), 4_194_304);
    let e = read_graph_from_reader(&b"p edge 4194305 0\n"[..], None, "iso.clq").unwrap_err();
    assert!(matches!(e, ReadError::HeaderExceedsData { .. }), "{e}");
}
