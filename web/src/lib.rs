//! The nurbs-patch web editor: an egui app that edits a trimmed NURBS patch in its attribute form
//! and shows it live (3D view and trim diagram). All geometry comes from the `nurbs-patch` core;
//! this crate holds UI state only.
//!
//! Built to WASM by `scripts/build-web.sh` (cargo + wasm-bindgen, no trunk) and started from
//! `index.html` through [`start`]. Natively the crate builds for its headless tests.

pub mod analysis;
pub mod app;
pub mod diagram_view;
pub mod focus;
pub mod fonts;
pub mod linked;
pub mod model_view;
pub mod panels;
pub mod pick;
pub mod platform;
pub mod preview;
pub mod refine;
pub mod scene_list;
pub mod share;
pub mod state;
pub mod trims;
pub mod view3d;
#[cfg(target_arch = "wasm32")]
mod web;

include!(concat!(env!("OUT_DIR"), "/examples.rs"));

#[cfg(target_arch = "wasm32")]
pub use web::start;
