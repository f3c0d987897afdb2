//! A fixed-rate control loop as a real robot would run it: build the map of a shipped scene
//! once, then at 1 kHz read the state, ask [`Controller::command`] for the command (limits
//! applied, no allocation), and apply it — here to a simulated robot integrated with the same
//! period (explicit Euler, as a motor driver holding the command for one period would).
//!
//! ```text
//! cargo run --release -p conav --example control_loop [scene.toml]
//! ```
//!
//! Prints the map build, then every 5 s of robot time the state and command of a kinematic
//! (speed-normalised, speed-limited) and a unicycle robot (forward-only, |v| ≤ 0.4, |ω| ≤ 1.5,
//! |v̇| ≤ 1, final heading π/2), and the time each control call took.

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::control::{Command, Controller, Kinematic, Pose, RobotState, SpeedProfile, Unicycle};
use conav::navigation::PulledBack;
use conav::scene::Scene;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/paper-fig2.toml").to_string()
    });
    let scene = Scene::load(&path)?;
    let started = Instant::now();
    let map = ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )?;
    println!(
        "{path}: map built in {:.3} s",
        started.elapsed().as_secs_f64()
    );
    let navigation = scene
        .navigation
        .ok_or("the scene has no [navigation] goal")?;
    let nav = PulledBack::new(&map, navigation.goal, navigation.k as u32)?;
    let start = scene.robots.first().ok_or("the scene has no robots")?.start;

    let dt = 1e-3; // 1 kHz
    let kinematic = Kinematic::new(1.0)?.with_speed(SpeedProfile::new(0.4, 0.05)?);
    let unicycle = Unicycle::new(0.4, 1.5)?
        .with_max_acceleration(1.0)?
        .with_final_heading(std::f64::consts::FRAC_PI_2)?;
    let controllers = [
        (
            "kinematic",
            Controller::new(&nav, kinematic.into())?.with_max_speed(0.4),
        ),
        ("unicycle", Controller::new(&nav, unicycle.into())?),
    ];
    for (name, controller) in &controllers {
        let mut position = start;
        let mut velocity = C64::new(0.0, 0.0);
        let mut pose = Pose {
            position: start,
            heading: 0.0,
        };
        let mut speed = 0.0;
        let mut worst = 0.0f64;
        let mut total = 0.0f64;
        let steps = 25_000;
        for step in 0..=steps {
            let state = if *name == "unicycle" {
                RobotState::Pose { pose, speed }
            } else {
                RobotState::Point { position, velocity }
            };
            let t0 = Instant::now();
            let command = controller.command(state, dt)?;
            let took = t0.elapsed().as_secs_f64();
            worst = worst.max(took);
            total += took;
            if step % 5000 == 0 {
                let at = if *name == "unicycle" {
                    pose.position
                } else {
                    position
                };
                print!(
                    "{name:>9} t = {:5.1} s  x = ({:+.4}, {:+.4})  ",
                    step as f64 * dt,
                    at.re,
                    at.im
                );
                match command {
                    Command::Velocity(u) => {
                        println!("u = ({:+.4}, {:+.4})  |u| = {:.3}", u.re, u.im, u.norm())
                    }
                    Command::Unicycle { v, omega } => {
                        println!("θ = {:+.3}  v = {v:+.4}  ω = {omega:+.4}", pose.heading)
                    }
                    Command::Force(f) => println!("force ({:+.4}, {:+.4})", f.re, f.im),
                }
            }
            match command {
                Command::Velocity(u) => {
                    position += dt * u;
                    velocity = u;
                }
                Command::Unicycle { v, omega } => {
                    pose.position += dt * v * C64::from_polar(1.0, pose.heading);
                    pose.heading += dt * omega;
                    speed = v;
                }
                Command::Force(_) => unreachable!("no dynamic robot here"),
            }
        }
        let at = if *name == "unicycle" {
            pose.position
        } else {
            position
        };
        println!(
            "{name:>9}: {:.2e} from the goal after {} s; control call mean {:.2} µs, worst {:.1} µs",
            (at - nav.goal()).norm(),
            steps as f64 * dt,
            1e6 * total / (steps + 1) as f64,
            1e6 * worst
        );
    }
    Ok(())
}
