//! Taguchi's confidence interval of a predicted mean and the confirmation
//! verdict, on the study's Table 3 data worked by hand.
//!
//! Worked example (python3, from the definitions; not from this crate):
//! Table 3 index I over L9, A B C factors, D blank, Taguchi's pooling rule.
//! D alone gives `V_e = 37.8147/2 = 18.91`; A's mean square `5.2250/2 = 2.61`
//! is below it, so A is pooled: `V_e = (5.2250 + 37.8147)/4 = 10.7599`,
//! `ν_e = 4`. The prediction at C1 B3 keeps B and C:
//! `μ̂ = 22.1056 + (10.0767 − 22.1056) + (13.5833 − 22.1056) = 1.5544`,
//! `n_eff = 9/(1 + 2 + 2) = 1.8`. The textbook F table gives
//! `F(0.05; 1, 4) = 7.71` (`= t(0.025; 4)² = 2.776445²= 7.708647`), so
//! `CI = ±sqrt(7.708647 · 10.7599 / 1.8) = ±6.78824` for the mean and
//! `±sqrt(7.708647 · 10.7599 · (1/1.8 + 1/3)) = ±8.58652` for the mean of
//! three confirmation runs.

use approx::assert_relative_eq;
use hmcvt_doe::anova::{AnovaOptions, Pooling, anova};
use hmcvt_doe::predict::{
    ConfirmationCheck, Domain, Flag, NO_ERROR_DF, Prediction, PredictionOptions, Subject, Verdict,
    ZERO_ERROR_MS, confirm, predict,
};
use hmcvt_doe::{Assignment, Column, DoeError, Goal, named};

const TABLE3_I: [f64; 9] = [18.28, 22.62, 27.20, 28.74, 34.11, 4.91, 47.41, 7.04, 8.64];

fn table3_columns() -> Vec<Column> {
    vec![
        Column::factor("A", "group 1", 0),
        Column::factor("B", "group 2", 1),
        Column::factor("C", "group 3", 2),
        Column::blank("D", 3),
    ]
}

fn four_factors() -> Vec<Column> {
    (0..4)
        .map(|i| Column::factor(["A", "B", "C", "D"][i], "f", i))
        .collect()
}

fn prediction(columns: &[Column], y: &[f64], pooling: Pooling, levels: &[usize]) -> Prediction {
    let l9 = named("L9").unwrap();
    let table = anova(&l9, columns, y, &AnovaOptions { pooling }).unwrap();
    predict(
        &l9,
        &Assignment::of_columns(columns.to_vec()),
        y,
        &table,
        levels,
        &PredictionOptions::default(),
    )
    .unwrap()
}

#[test]
fn worked_example_matches_the_hand_computation() {
    let p = prediction(
        &table3_columns(),
        &TABLE3_I,
        Pooling::BelowErrorMeanSquare,
        &[3, 3, 1],
    );
    assert_relative_eq!(p.mean, 1.554_444_444_444_445_8, max_relative = 1e-12);
    assert_eq!(p.left_out, vec!["A"]);
    let labels: Vec<&str> = p.terms.iter().map(|t| t.label.as_str()).collect();
    assert_eq!(labels, ["B", "C"]);
    assert_relative_eq!(p.n_eff, 1.8);
    let e = p.error.unwrap();
    assert_eq!(e.df, 4);
    assert_relative_eq!(e.ms, 10.759_911_111_111_117, max_relative = 1e-10);
    // The textbook table value, to its printed precision, and the exact one.
    assert!((e.f_critical - 7.71).abs() < 0.005, "{}", e.f_critical);
    assert_relative_eq!(e.f_critical, 7.708_647_422_176_815, max_relative = 1e-8);
    assert_relative_eq!(
        p.half_width(None).unwrap(),
        6.788_239_873_712_904,
        max_relative = 1e-8
    );
    assert_relative_eq!(
        p.half_width(Some(3)).unwrap(),
        8.586_519_721_802_613,
        max_relative = 1e-8
    );
    assert_relative_eq!(
        p.half_width(Some(1)).unwrap(),
        11.358_897_905_720_616,
        max_relative = 1e-8
    );
    let ci = p.interval().unwrap();
    assert_relative_eq!(ci.lo, p.mean - 6.788_239_873_712_904, max_relative = 1e-8);
    assert_eq!(p.half_width(Some(0)), None);
}

#[test]
fn pooled_factors_do_not_change_the_prediction() {
    // A is pooled: its level is irrelevant.
    let at = |a| {
        prediction(
            &table3_columns(),
            &TABLE3_I,
            Pooling::BelowErrorMeanSquare,
            &[a, 3, 1],
        )
        .mean
    };
    assert_eq!(at(1), at(2));
    assert_eq!(at(2), at(3));
}

#[test]
fn no_interval_without_error_degrees_of_freedom() {
    // Table 9's situation: four factors in an L9, nothing pooled.
    let p = prediction(&four_factors(), &TABLE3_I, Pooling::None, &[1, 1, 1, 1]);
    assert_eq!(p.error, None);
    assert_eq!(p.no_interval.as_deref(), Some(NO_ERROR_DF));
    assert_eq!(p.interval(), None);
    // Every factor in the model of a saturated array: n_eff = 9/9, and the
    // prediction at a run's levels is that run (run 1 is 1111).
    assert_relative_eq!(p.n_eff, 1.0);
    assert_relative_eq!(p.mean, TABLE3_I[0], max_relative = 1e-12);
    // Taguchi's rule creates an error and so an interval.
    let p = prediction(
        &four_factors(),
        &TABLE3_I,
        Pooling::BelowErrorMeanSquare,
        &[1, 1, 1, 1],
    );
    assert!(p.interval().is_some());
}

#[test]
fn no_interval_with_a_zero_error() {
    // y depends on A only: the blank column's sum of squares is zero.
    let l9 = named("L9").unwrap();
    let y: Vec<f64> = (0..9).map(|r| (r / 3) as f64 * 2.0).collect();
    let columns = [Column::factor("A", "a", 0), Column::blank("e", 1)];
    let table = anova(&l9, &columns, &y, &AnovaOptions::default()).unwrap();
    let p = predict(
        &l9,
        &Assignment::of_columns(columns.to_vec()),
        &y,
        &table,
        &[1],
        &PredictionOptions::default(),
    )
    .unwrap();
    assert_eq!(p.no_interval.as_deref(), Some(ZERO_ERROR_MS));
    assert_eq!(p.mean, 0.0);
}

#[test]
fn invalid_inputs_are_errors() {
    let l9 = named("L9").unwrap();
    let columns = table3_columns();
    let table = anova(&l9, &columns, &TABLE3_I, &AnovaOptions::default()).unwrap();
    let cols = Assignment::of_columns(columns);
    let ok = PredictionOptions::default();
    fn check(r: hmcvt_doe::Result<Prediction>, expect: &str) {
        match r {
            Err(e) => assert!(e.to_string().contains(expect), "{e} lacks {expect}"),
            Ok(p) => panic!("expected an error containing {expect}, got {p:?}"),
        }
    }
    check(
        predict(&l9, &cols, &TABLE3_I, &table, &[1, 1], &ok),
        "2 levels given for 3 factors",
    );
    check(
        predict(&l9, &cols, &TABLE3_I, &table, &[1, 4, 1], &ok),
        "factor B has no level 4 (levels 1 to 3)",
    );
    check(
        predict(&l9, &cols, &TABLE3_I, &table, &[0, 1, 1], &ok),
        "factor A has no level 0",
    );
    check(
        predict(&l9, &cols, &TABLE3_I[..8], &table, &[1, 1, 1], &ok),
        "8 responses for an array of 9 runs",
    );
    for alpha in [0.0, 1.0, f64::NAN, -0.1] {
        check(
            predict(
                &l9,
                &cols,
                &TABLE3_I,
                &table,
                &[1, 1, 1],
                &PredictionOptions { alpha },
            ),
            "the risk α must lie between 0 and 1",
        );
    }
    let other = anova(&l9, &four_factors(), &TABLE3_I, &AnovaOptions::default()).unwrap();
    check(
        predict(&l9, &cols, &TABLE3_I, &other, &[1, 1, 1], &ok),
        "not the ANOVA of these columns",
    );
    let mut y = TABLE3_I;
    y[4] = f64::NAN;
    check(
        predict(&l9, &cols, &y, &table, &[1, 1, 1], &ok),
        "response of run 5 is not a finite number",
    );
}

fn worked() -> Prediction {
    prediction(
        &table3_columns(),
        &TABLE3_I,
        Pooling::BelowErrorMeanSquare,
        &[3, 3, 1],
    )
}

#[test]
fn confirmation_verdicts_and_flags() {
    let p = worked();
    let half3 = 8.586_519_721_802_613;
    let check_smaller = ConfirmationCheck {
        goal: Some(Goal::SmallerIsBetter),
        runs: &TABLE3_I,
        domain: Domain::NON_NEGATIVE,
    };
    // (observations, verdict, flags)
    let cases: Vec<(Vec<f64>, Verdict, Vec<Flag>)> = vec![
        // Inside μ̂ ± CI(3): confirmed, better than run 6 (4.91).
        (vec![2.0, 3.0, 1.0], Verdict::Confirmed, vec![]),
        // Mean just inside the upper bound, but worse than the best run.
        (
            vec![p.mean + half3 - 1e-6; 3],
            Verdict::Confirmed,
            vec![Flag::WorseThanBestRun {
                subject: Subject::Observed,
                value: p.mean + half3 - 1e-6,
                run: 6,
                best: 4.91,
            }],
        ),
        // Outside: not confirmed.
        (
            vec![30.0, 31.0, 32.0],
            Verdict::NotConfirmed,
            vec![Flag::WorseThanBestRun {
                subject: Subject::Observed,
                value: 31.0,
                run: 6,
                best: 4.91,
            }],
        ),
        // A negative observation of a non-negative index.
        (
            vec![-1.0],
            Verdict::Confirmed,
            vec![Flag::BelowDomain {
                subject: Subject::Observed,
                value: -1.0,
                min: 0.0,
            }],
        ),
    ];
    for (obs, verdict, flags) in cases {
        let c = confirm(&p, &obs, &check_smaller).unwrap();
        assert_eq!(c.verdict, verdict, "{obs:?}");
        assert_eq!(c.flags, flags, "{obs:?}");
        assert_eq!(c.replicates, obs.len());
        let w = p.half_width(Some(obs.len())).unwrap();
        assert_eq!(c.interval.unwrap().hi, p.mean + w);
    }
}

#[test]
fn prediction_outside_the_domain_and_worse_than_the_best_run() {
    let p = worked();
    // A domain [5, 100] puts μ̂ = 1.55 below its minimum.
    let check = ConfirmationCheck {
        goal: Some(Goal::LargerIsBetter),
        runs: &TABLE3_I,
        domain: Domain {
            min: Some(5.0),
            max: Some(100.0),
        },
    };
    let c = confirm(&p, &[1.0], &check).unwrap();
    let kinds: Vec<String> = c.flags.iter().map(Flag::message).collect();
    assert_eq!(
        kinds,
        [
            "the predicted value 1.55444 is below the physical minimum 5: the \
             additive model is extrapolating",
            "the observed value 1 is below the physical minimum 5: the additive model is \
             extrapolating",
            "the predicted value 1.55444 is worse than run 7 of the array (47.41): \
             the recommended levels do not beat the best run",
            "the observed value 1 is worse than run 7 of the array (47.41): the recommended \
             levels do not beat the best run",
        ]
    );
    // Nominal-is-best: the distance to the target counts.
    let check = ConfirmationCheck {
        goal: Some(Goal::NominalIsBest { target: 20.0 }),
        runs: &TABLE3_I,
        domain: Domain::default(),
    };
    let c = confirm(&p, &[19.0], &check).unwrap();
    // Run 1 (18.28) is 1.72 from 20; the observation 19 is 1 from it.
    assert_eq!(
        c.flags,
        vec![Flag::WorseThanBestRun {
            subject: Subject::Predicted,
            value: p.mean,
            run: 1,
            best: 18.28,
        }]
    );
    assert_eq!(c.verdict, Verdict::NotConfirmed);
    assert_eq!(c.verdict.to_string(), "not confirmed");
}

#[test]
fn no_verdict_without_an_interval() {
    let p = prediction(&four_factors(), &TABLE3_I, Pooling::None, &[1, 1, 1, 1]);
    let c = confirm(&p, &[100.0], &ConfirmationCheck::default()).unwrap();
    assert_eq!(c.verdict, Verdict::NoInterval);
    assert_eq!(c.interval, None);
    assert!(c.flags.is_empty());
}

#[test]
fn confirmation_errors() {
    let p = worked();
    let none = ConfirmationCheck::default();
    let msg = |r: hmcvt_doe::Result<_>| match r {
        Err(DoeError::Invalid(m)) => m,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        msg(confirm(&p, &[], &none)),
        "a confirmation needs at least one observation"
    );
    assert_eq!(
        msg(confirm(&p, &[1.0, f64::INFINITY], &none)),
        "confirmation observation 2 is not a finite number"
    );
    let bad_target = ConfirmationCheck {
        goal: Some(Goal::NominalIsBest { target: f64::NAN }),
        ..none
    };
    assert_eq!(
        msg(confirm(&p, &[1.0], &bad_target)),
        "the nominal-is-best target is not finite"
    );
}

#[test]
fn recommended_levels_that_are_a_run_of_the_array_are_named_and_compared_with_the_others() {
    let check = ConfirmationCheck {
        goal: Some(Goal::SmallerIsBetter),
        runs: &TABLE3_I,
        domain: Domain::NON_NEGATIVE,
    };
    // A2 B3 C1 is run 6, the best run (4.91): its confirmation repeats it,
    // so an observation above 4.91 is the spread, not worse levels.
    let p = prediction(
        &table3_columns(),
        &TABLE3_I,
        Pooling::BelowErrorMeanSquare,
        &[2, 3, 1],
    );
    assert_eq!(p.run, Some(6));
    let c = confirm(&p, &[6.0], &check).unwrap();
    assert_eq!(
        c.flags,
        vec![Flag::RecommendedIsRun {
            run: 6,
            response: 4.91,
            best: true
        }]
    );
    assert_eq!(
        c.flags[0].message(),
        "the recommended levels are run 6 of the array, its best run (4.91): the confirmation repeats it"
    );
    // A3 B3 C2 is run 9 (8.64): named, and still worse than run 6.
    let p = prediction(
        &table3_columns(),
        &TABLE3_I,
        Pooling::BelowErrorMeanSquare,
        &[3, 3, 2],
    );
    assert_eq!(p.run, Some(9));
    let c = confirm(&p, &[8.64], &check).unwrap();
    let messages: Vec<String> = c.flags.iter().map(Flag::message).collect();
    assert_eq!(
        messages[0],
        "the recommended levels are run 9 of the array (8.64)"
    );
    assert!(
        c.flags.contains(&Flag::WorseThanBestRun {
            subject: Subject::Observed,
            value: 8.64,
            run: 6,
            best: 4.91,
        }),
        "{messages:?}"
    );
    // Levels of no run: no such flag (A3 B3 C1 is not a run of L9).
    assert_eq!(worked().run, None);
}
