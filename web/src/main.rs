//! The nurbs-patch web editor (filled by the editor issue).
fn main() {}
