//! The examples' cores (`examples/paper`, `examples/sweep`, `examples/operating_map`),
//! included through `#[path]` (no copy) at the crate root, where their `crate::` paths
//! expect each other. One test binary (docs/testing.md).

#[path = "../../examples/paper/analysis.rs"]
mod analysis;
#[path = "../../examples/paper/comparison.rs"]
mod comparison;
#[path = "../../examples/paper/figures.rs"]
mod figures;
#[path = "../../examples/paper/forces.rs"]
mod forces;
#[path = "../../examples/paper/importer.rs"]
mod importer;
#[path = "../../examples/paper/summary.rs"]
mod summary;

#[allow(dead_code)] // parts used only by the example binary
#[path = "../../examples/sweep/engine.rs"]
mod engine;
#[allow(dead_code)] // parts used only by the example binary
#[path = "../../examples/operating_map/map.rs"]
mod map;
#[allow(dead_code)] // parts used only by the example binary
#[path = "../../examples/sweep/parameters.rs"]
mod parameters;
#[allow(dead_code)] // parts used only by the example binary
#[path = "../../examples/sweep/statistics.rs"]
mod statistics;

mod operating_map;
mod paper_comparison;
mod paper_summary;
mod sweep_statistics;
