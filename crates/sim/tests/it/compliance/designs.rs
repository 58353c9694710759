//! Every F2(N)→F3(P) and F(H)→F1(P) schedule of the shipped designs runs on
//! the compliant transmission: no failure, a closed energy balance and a
//! solver effort of the rigid model's order.

use super::compliant;
use hmcvt_sim::*;
use serde_json::Value;

const DESIGNS: [(&str, &str); 6] = [
    (
        "f2n-f3p-groups-l9",
        include_str!("../../../../../designs/f2n-f3p-groups-l9.json"),
    ),
    (
        "f2n-f3p-planetary-l9",
        include_str!("../../../../../designs/f2n-f3p-planetary-l9.json"),
    ),
    (
        "f2n-f3p-group3-schemes",
        include_str!("../../../../../designs/f2n-f3p-group3-schemes.json"),
    ),
    (
        "f2n-f3p-bench",
        include_str!("../../../../../designs/f2n-f3p-bench.json"),
    ),
    (
        "fh-f1p-l9",
        include_str!("../../../../../designs/fh-f1p-l9.json"),
    ),
    (
        "fh-f1p-bench",
        include_str!("../../../../../designs/fh-f1p-bench.json"),
    ),
];

/// Taguchi's L9 (0-based levels).
const L9: [[usize; 4]; 9] = [
    [0, 0, 0, 0],
    [0, 1, 1, 1],
    [0, 2, 2, 2],
    [1, 0, 1, 2],
    [1, 1, 2, 0],
    [1, 2, 0, 1],
    [2, 0, 2, 1],
    [2, 1, 0, 2],
    [2, 2, 1, 0],
];

/// The level combinations a design file's runs may take: its explicit runs,
/// the L9 when every column carries a factor, or else every combination
/// (which contains the runs of any column assignment).
fn level_sets(d: &Value, k: usize) -> Vec<Vec<usize>> {
    if let Some(runs) = d["experiment"]["runs"].as_array() {
        return runs
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|l| l.as_u64().unwrap() as usize - 1)
                    .collect()
            })
            .collect();
    }
    assert_eq!(d["experiment"]["array"], "L9");
    if k == 4 {
        return L9.iter().map(|r| r.to_vec()).collect();
    }
    let mut all = vec![vec![]];
    for _ in 0..k {
        all = all
            .into_iter()
            .flat_map(|p: Vec<usize>| {
                (0..3).map(move |l| {
                    let mut q = p.clone();
                    q.push(l);
                    q
                })
            })
            .collect();
    }
    all
}

fn shifts(d: &Value) -> Vec<Shift> {
    let c = &d["condition"];
    let cond = OperatingCondition {
        engine_speed_rpm: c["engine_speed_rpm"].as_f64().unwrap(),
        load_torque_nm: c["load_torque_nm"].as_f64().unwrap(),
        main_pressure_bar: c["main_pressure_bar"].as_f64().unwrap(),
        speed_valve_flow_l_min: c["speed_valve_flow_l_min"].as_f64().unwrap(),
    };
    let (from, to) = (
        d["shift"]["from"].as_str().unwrap(),
        d["shift"]["to"].as_str().unwrap(),
    );
    let factors = d["factors"].as_array().unwrap();
    let names = |v: &Value| -> Vec<String> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap().to_string())
            .collect()
    };
    level_sets(d, factors.len())
        .into_iter()
        .map(|levels| {
            let mut s = Shift::new(from, to, cond);
            for (f, &l) in factors.iter().zip(&levels) {
                let t = f["level_times_s"][l].as_f64().unwrap();
                let cl = names(&f["clutches"]);
                s = s.at(&cl.iter().map(String::as_str).collect::<Vec<_>>(), t);
            }
            for f in d["fixed"].as_array().into_iter().flatten() {
                let cl = names(&f["clutches"]);
                let t = f["time_s"].as_f64().unwrap();
                s = s.at(&cl.iter().map(String::as_str).collect::<Vec<_>>(), t);
            }
            s
        })
        .collect()
}

#[test]
fn the_shipped_designs_run_on_the_compliant_transmission() {
    let (rigid, soft) = (Transmission::reference(), compliant());
    let (mut steps_rigid, mut steps_soft, mut runs) = (0usize, 0usize, 0usize);
    for (name, json) in DESIGNS {
        let d: Value = serde_json::from_str(json).unwrap();
        for shift in shifts(&d) {
            let r = simulate(&rigid, &shift).unwrap();
            let o = simulate(&soft, &shift)
                .unwrap_or_else(|e| panic!("{name}: {:?} fails: {e}", shift.commands));
            assert!(
                o.energy.relative_residual() < 1e-3,
                "{name}: residual {:e}",
                o.energy.relative_residual()
            );
            assert!(o.indices.speed_drop_percent.is_finite());
            assert!(
                o.stats.steps < 3 * r.stats.steps + 500,
                "{name}: {} steps against the rigid model's {}",
                o.stats.steps,
                r.stats.steps
            );
            steps_rigid += r.stats.steps;
            steps_soft += o.stats.steps;
            runs += 1;
        }
    }
    assert!(runs >= 50, "{runs} schedules");
    // On the whole, compliance costs steps but not an order of magnitude.
    assert!(
        steps_soft < 3 * steps_rigid,
        "{steps_soft} vs {steps_rigid}"
    );
}
