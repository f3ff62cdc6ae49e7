//! Readers and writers for graph files (DIMACS, MatrixMarket, edge lists).
