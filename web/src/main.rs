//! The editor runs in the browser (`make run`); this native binary only says so.
fn main() {
    println!("nurbs-patch-editor is a web app: run `make run` and open the printed URL.");
}
