use conav::C64;
use conav::conformal::nodes::sample;
use conav::conformal::simply::SimpleMap;
use conav::conformal::spectral::Spectral;
use conav::geometry::Curve;
use std::time::Instant;

#[derive(Debug)]
struct E;
impl Curve for E {
    fn point(&self, t: f64) -> C64 {
        C64::new(2.0 * t.cos(), -t.sin())
    }
    fn deriv(&self, t: f64) -> C64 {
        C64::new(-2.0 * t.sin(), -t.cos())
    }
    fn deriv2(&self, t: f64) -> C64 {
        C64::new(-2.0 * t.cos(), t.sin())
    }
}
fn main() {
    for n in [256usize, 512, 1024, 2048] {
        let (eta, deta) = sample(&E, n);
        let sp = Spectral::new(n);
        let t = Instant::now();
        let reps = 5;
        let mut m = None;
        for _ in 0..reps {
            m = SimpleMap::exterior(&eta, &deta, C64::new(0.0, 0.0), &sp);
        }
        let solve = t.elapsed().as_secs_f64() / reps as f64;
        let m = m.unwrap();
        let pts: Vec<C64> = (0..4 * n).map(|k| C64::from_polar(3.0, k as f64)).collect();
        let t = Instant::now();
        let mut acc = C64::new(0.0, 0.0);
        for p in &pts {
            acc += m.eval(*p).0;
        }
        let ev = t.elapsed().as_secs_f64();
        println!(
            "n={n}: map {:.2} ms, eval 4n pts {:.2} ms ({:.1} ns/node-term) {acc}",
            solve * 1e3,
            ev * 1e3,
            ev * 1e9 / (4 * n * n) as f64
        );
    }
}
