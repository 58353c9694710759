//! The study's 37 clutch conditions come out of the data and every one is a
//! valid constrained mode (unit tests: modes are internal to the model).

use super::{Mode, ModeKey};
use crate::conditions::clutch_conditions;
use crate::model::Model;
use crate::transmission::Transmission;
use nalgebra::DMatrix;

#[test]
fn thirty_seven_conditions_each_a_consistent_mode() {
    let t = Transmission::reference();
    let conds = clutch_conditions(&t).unwrap();
    assert_eq!(conds.len(), 37);
    let mut seen = std::collections::BTreeSet::new();
    let model = Model::new(&t).unwrap();
    let n = model.n_bodies();
    for c in &conds {
        assert!(
            seen.insert((c.engaged.clone(), c.switching.clone())),
            "duplicate condition {c:?}"
        );
        let locked: Vec<usize> = c
            .engaged
            .iter()
            .map(|x| model.clutch(x, "").unwrap())
            .collect();
        let mode = Mode::new(
            &model,
            ModeKey {
                sleeves: 1,
                locked: locked.clone(),
                load_held: false,
            },
        )
        .unwrap();
        // Independent rank count by SVD of all constraint rows.
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for cp in &model.couplings {
            let mut r = vec![0.0; n];
            for &(i, k) in &cp.terms {
                r[i] += k;
            }
            rows.push(r);
        }
        let s1 = &model.sleeves[0];
        let mut r = vec![0.0; n];
        r[s1.a.0] += s1.a.1;
        r[s1.b.0] -= s1.b.1;
        rows.push(r);
        for &i in &locked {
            rows.push(model.clutches[i].row(n));
        }
        let m = DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c]);
        let rank = m
            .svd(false, false)
            .singular_values
            .iter()
            .filter(|s| **s > 1e-9)
            .count();
        assert_eq!(mode.dof, n - rank, "{c:?}");
        // P keeps every constraint and is J-symmetric.
        for row in &rows {
            for k in 0..n {
                let col: f64 = (0..n).map(|j| row[j] * mode.projection[j * n + k]).sum();
                assert!(col.abs() < 1e-9, "{c:?}: constraint violated by P");
            }
        }
        for a in 0..n {
            for b in 0..n {
                assert!((mode.projection[a * n + b] - mode.projection[b * n + a]).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn redundant_lockups_are_dropped_not_inverted() {
    // C1..C4 all locked: the planetary turns as a block and one of C3/C4 is
    // implied by the others; the later one carries no torque.
    let t = Transmission::reference();
    let model = Model::new(&t).unwrap();
    let locked: Vec<usize> = ["C2", "C4", "C5", "C1", "C3"]
        .iter()
        .map(|x| model.clutch(x, "").unwrap())
        .collect();
    let mode = Mode::new(
        &model,
        ModeKey {
            sleeves: 1,
            locked,
            load_held: false,
        },
    )
    .unwrap();
    assert!(mode.reactions[..4].iter().all(Option::is_some));
    assert!(mode.reactions[4].is_none(), "C3 is redundant");
    assert_eq!(mode.dof, 1, "engine and everything else as one");
}

#[test]
fn a_locked_clutchs_torque_holds_its_slip_still() {
    // Applied to the mode without it, the torque a locked clutch carries
    // gives the same accelerations as the lock: zero slip acceleration.
    // (This fails if the reaction leaves out the inertia forces.)
    let t = Transmission::reference();
    let model = Model::new(&t).unwrap();
    let n = model.n_bodies();
    let taus: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            (0..n)
                .map(|i| ((i * 7 + k * 3) % 11) as f64 * 40.0 - 200.0)
                .collect()
        })
        .collect();
    let mut checked = 0;
    for c in clutch_conditions(&t).unwrap() {
        let locked: Vec<usize> = c
            .engaged
            .iter()
            .map(|x| model.clutch(x, "").unwrap())
            .collect();
        let Some((&last, rest)) = locked.split_last() else {
            continue;
        };
        let key = |l: Vec<usize>| ModeKey {
            sleeves: 1,
            locked: l,
            load_held: false,
        };
        let with = Mode::new(&model, key(locked.clone())).unwrap();
        let without = Mode::new(&model, key(rest.to_vec())).unwrap();
        if with.reactions[locked.len() - 1].is_none() {
            continue;
        }
        let cl = &model.clutches[last];
        for tau in &taus {
            let lam = with.reaction(locked.len() - 1, tau);
            let mut held = tau.clone();
            cl.apply(lam, &mut held);
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            with.accelerations(tau, &mut a);
            without.accelerations(&held, &mut b);
            let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            assert!(cl.slip(&b).abs() < 1e-9 * scale, "{c:?}: slip accelerates");
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-9 * scale, "{c:?}: {a:?} vs {b:?}");
            }
        }
        checked += 1;
    }
    assert!(checked > 20, "only {checked} conditions checked");
}
