//! `conav` — command-line front end: argument parsing, I/O, progress and exit codes.

fn main() {
    println!("conav: under construction");
}
