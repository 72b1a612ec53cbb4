//! `report.json`, `report.md`, `pareto.svg` and `pareto.png`.
