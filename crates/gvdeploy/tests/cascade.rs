//! The cascade's bounds against the nonlinear simulation: one agent (its real MPC, law (11) and
//! observer (12)) flying one quadrotor at the centre of an empty workspace, so that the nominal
//! input stays 0 and the measurement error alone moves the motors. A small bias step must move
//! the duty cycles by the step-response peak times its size; a worst-case noise sequence (the
//! signs of the impulse response) by the ℓ1 gain times its bound.

use gvdeploy::agent::{Agent, AgentConfig, StepInput};
use gvdeploy::design::{DesignParams, TubeDesign, TubeSettings};
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{analyse_cascade, InnerLoopGains, Plant, Quadrotor, QuadrotorParams};
use nalgebra::Matrix2;
use std::sync::Arc;

/// Flies one agent for `periods` with measurement error `r(k)`; the largest duty deviation from
/// hover over the flight, and at the first inner step of the last period.
fn fly(l: f64, r: impl Fn(usize) -> Vec2, periods: usize) -> (f64, f64, TubeDesign) {
    let params = QuadrotorParams::default();
    let design = paper_design_with_observer(l);
    let workspace = design.params().workspace.clone();
    let mut agent = Agent::new(
        0,
        Arc::new(design.clone()),
        AgentConfig::paper(),
        workspace,
        Vec2::zeros(),
    )
    .unwrap();
    let mut q = Quadrotor::new(params.clone(), Vec2::zeros())
        .unwrap()
        .log_every(1);
    for k in 0..periods {
        let y = q.position() + r(k);
        let v = agent.step(StepInput::all(Some(y), &[])).command;
        q.advance(v, design.params().settings.ts);
    }
    let hover = params.hover_duty();
    let dev = |s: &gvdeploy::plant::QuadrotorSample| {
        s.duty.iter().fold(0.0f64, |m, u| m.max((u - hover).abs()))
    };
    let samples = q.samples();
    let peak = samples.iter().map(dev).fold(0.0, f64::max);
    let per = (design.params().settings.ts / params.inner_dt).round() as usize;
    // sample i holds the duty of inner step i (the first sample is the hover at t = 0)
    let last_first = dev(&samples[(periods - 1) * per + 1]);
    (peak, last_first, design)
}

#[test]
fn a_small_bias_step_moves_the_motors_by_the_step_peak() {
    for l in [1.0, 0.5] {
        let b = 0.02;
        let (peak, _, design) = fly(l, |k| Vec2::new(if k >= 5 { b } else { 0.0 }, 0.0), 120);
        let p = QuadrotorParams::default();
        let g = InnerLoopGains::design(&p).unwrap();
        let report = cascade_of(&design, &p, &g);
        let predicted = report.step_peak[0].iter().fold(0.0f64, |m, &x| m.max(x)) * b;
        println!("L = {l}: simulated peak {peak:.5}, predicted {predicted:.5}");
        assert!(
            (peak - predicted).abs() <= 0.05 * predicted,
            "L = {l}: {peak} vs {predicted}"
        );
    }
}

#[test]
fn worst_case_noise_moves_the_motors_by_the_l1_gain() {
    for l in [0.5, 1.0] {
        worst_case_noise(l);
    }
}

/// The paper's tube with the observer gain `L = l I`.
fn paper_design_with_observer(l: f64) -> TubeDesign {
    TubeDesign::new(DesignParams {
        settings: TubeSettings {
            l: Matrix2::identity() * l,
            ..TubeSettings::paper()
        },
        ..DesignParams::paper()
    })
    .unwrap()
}

fn worst_case_noise(l: f64) {
    let amplitude = 0.002;
    let p = QuadrotorParams::default();
    let g = InnerLoopGains::design(&p).unwrap();
    let design = paper_design_with_observer(l);
    let report = cascade_of(&design, &p, &g);
    // the signs that add up at the first inner step of period T, on the motor that peaks: found
    // from the simulated impulse response of a small noise pulse
    // long enough for the impulse response to die out (0.964^300 ~ 2e-5 with L = I)
    let periods = 300;
    let pulse = 1e-3;
    let hover = p.hover_duty();
    let response: Vec<[f64; 4]> = {
        let params = p.clone();
        let mut agent = Agent::new(
            0,
            Arc::new(design.clone()),
            AgentConfig::paper(),
            design.params().workspace.clone(),
            Vec2::zeros(),
        )
        .unwrap();
        let mut q = Quadrotor::new(params, Vec2::zeros()).unwrap().log_every(1);
        for k in 0..periods {
            let r = if k == 0 {
                Vec2::new(pulse, 0.0)
            } else {
                Vec2::zeros()
            };
            let v = agent
                .step(StepInput::all(Some(q.position() + r), &[]))
                .command;
            q.advance(v, design.params().settings.ts);
        }
        let per = (design.params().settings.ts / p.inner_dt).round() as usize;
        (0..periods)
            .map(|k| {
                let d = q.samples()[k * per + 1].duty;
                [0, 1, 2, 3].map(|i| (d[i] - hover) / pulse)
            })
            .collect()
    };
    // the impulse response h(n) is seen at period n + 1 (r(0) enters the estimate at 1)
    let motor = (0..4)
        .max_by(|&a, &b| {
            let s = |m: usize| response.iter().map(|h| h[m].abs()).sum::<f64>();
            s(a).total_cmp(&s(b))
        })
        .unwrap_or(0);
    let t = periods - 1;
    // duty at period t = Σ_k r(k) h(t − k): each r(k) takes the sign of its weight
    let sign = |k: usize| response[t - k][motor].signum();
    let (_, last_first, _) = fly(l, |k| Vec2::new(amplitude * sign(k.min(t)), 0.0), periods);
    let predicted = report.noise_gain[0][motor] * amplitude;
    println!("L = {l}: worst-case noise: simulated {last_first:.5}, ℓ1 bound {predicted:.5}");
    assert!(
        last_first <= predicted * 1.02,
        "the bound holds: {last_first} vs {predicted}"
    );
    assert!(
        last_first >= 0.98 * predicted,
        "and is reached: {last_first} vs {predicted}"
    );
}

/// The paper's scenario with seed 321 flew away before the MPC limited the change of `v̄`: at
/// t = 1.2 s a fallback switched agent 3's reference by 2.8 m/s in one period, the motors
/// saturated and the saturated loop diverged (margin −0.26 m). With the limit the validator
/// derives, the same run is safe and no applied `v̄` — read off the logged nominals, not the
/// agents' state — changes by more than it.
#[test]
fn the_papers_seed_321_flies_safely_with_the_input_change_limit() {
    use gvdeploy::sim::{PlantModel, Scenario, Simulation};
    let mut scenario = Scenario::paper();
    scenario.seed = 321;
    let PlantModel::Quadrotor(params) = scenario.plant.clone() else {
        panic!("the paper's plant is a quadrotor")
    };
    let plan = scenario.clone().plan().unwrap();
    let limit = plan.input_change().unwrap();
    // the 15° tilt's acceleration over one period: 0.2 · 9.81 · tan 15°
    assert!((limit - 0.5257).abs() < 1e-4, "{limit}");
    let gains = plan.inner_loops().unwrap().clone();
    let ts = scenario.controller.ts();
    let mut sim = Simulation::from_plan(plan, |x| {
        Quadrotor::with_gains(params.clone(), gains.clone(), x)
    })
    .unwrap();
    let mut nominals: Vec<Vec<Vec2>> = Vec::new();
    while !sim.finished() {
        let step = sim.step();
        nominals.push(step.agents.iter().map(|a| a.nominal).collect());
    }
    assert!(sim.monitor().safe(), "{:?}", sim.monitor().first_violation);
    let mut largest: f64 = 0.0;
    for agent in 0..4 {
        let mut prev = Vec2::zeros();
        for w in nominals.windows(2) {
            let v = (w[1][agent] - w[0][agent]) / ts;
            largest = largest.max((v - prev).amax());
            prev = v;
        }
    }
    assert!(largest <= limit * (1.0 + 1e-9), "{largest} > {limit}");
    // the limit was reached (at the fallback), so it is what made the difference
    assert!(largest > 0.9 * limit, "{largest}");
}

/// The lag figure against the nonlinear quadrotor: the tube law (11) and observer (12) written
/// out here (not the agent's code), the nominal stepping from rest to 0.1 m/s on x, no
/// measurement error. The largest `|x − x̄|` at the control steps must be the lag's step peak
/// (`lag_per_speed`) times 0.1 m/s, within 5 %; and a step on x must leave y alone.
#[test]
fn a_nominal_speeding_up_lags_by_the_lag_per_speed() {
    for l in [1.0, 0.5] {
        let params = QuadrotorParams::default();
        let gains = InnerLoopGains::design(&params).unwrap();
        let design = paper_design_with_observer(l);
        let (ts, k, lg) = (
            design.params().settings.ts,
            design.k(),
            design.params().settings.l,
        );
        let report = analyse_cascade(&params, &gains, ts, &k, &lg);
        let speed = Vec2::new(0.1, 0.0);
        let mut q = Quadrotor::with_gains(params.clone(), gains.clone(), Vec2::zeros());
        let (mut x_hat, mut x_bar) = (Vec2::zeros(), Vec2::zeros());
        let (mut lag_x, mut lag_y) = (0.0f64, 0.0f64);
        for _ in 0..200 {
            let y = q.position();
            let e = y - x_bar;
            lag_x = lag_x.max(e.x.abs());
            lag_y = lag_y.max(e.y.abs());
            let v = speed + k * (x_hat - x_bar);
            x_hat = x_hat + v * ts + lg * (y - x_hat);
            x_bar += speed * ts;
            q.advance(v, ts);
        }
        let predicted = report.lag_per_speed[0][0] * speed.x;
        println!("L = {l}: simulated lag {lag_x:.5}, predicted {predicted:.5}");
        assert!(
            (lag_x - predicted).abs() <= 0.05 * predicted,
            "L = {l}: {lag_x} vs {predicted}"
        );
        assert!(lag_y < 1e-3 * lag_x && report.lag_per_speed[1][0] < 1e-9);
    }
}

/// The cascade's report for a design's `Ts`, `K` and `L`.
fn cascade_of(
    design: &TubeDesign,
    p: &QuadrotorParams,
    g: &InnerLoopGains,
) -> gvdeploy::plant::CascadeReport {
    let (ts, l) = (design.params().settings.ts, design.params().settings.l);
    analyse_cascade(p, g, ts, &design.k(), &l)
}
