//! SVG plots: well-formed XML, labels present as text, deterministic bytes,
//! errors for bad input, decimation of long traces.
//!
//! Set `HMCVT_PLOT_EXAMPLES=DIR` to also write the example plots to `DIR` for
//! a look (`example_plots_render`).

use hmcvt_runner::render::plot::{
    FactorEffect, MainEffects, Marker, Panel, PlotError, Series, level_plot, main_effects_plot,
    time_plot, time_plot_with_markers,
};

const SIZE: (u32, u32) = (1000, 760);

/// A synthetic F2N→F3P shift sampled at `hz` from 8 s to 14 s: the clutches
/// C6/C7 release at 9.5 s, C1/C3 and C2/C4 engage at 10.0 s and 10.5 s.
fn shift_panels(hz: f64) -> Vec<Panel> {
    let n = (6.0 * hz) as usize;
    let t: Vec<f64> = (0..=n).map(|i| 8.0 + i as f64 / hz).collect();
    let smooth = |x: f64, at: f64, width: f64| 0.5 * (1.0 + ((x - at) / width).tanh());
    let input: Vec<(f64, f64)> = t
        .iter()
        .map(|&x| (x, 2200.0 - 90.0 * (-((x - 10.6) / 0.25).powi(2)).exp()))
        .collect();
    let hm: Vec<(f64, f64)> = t
        .iter()
        .map(|&x| (x, 1450.0 - 900.0 * smooth(x, 10.3, 0.15)))
        .collect();
    let out: Vec<(f64, f64)> = t
        .iter()
        .map(|&x| {
            let ripple = 25.0 * (-(x - 10.55).abs() / 0.2).exp() * (40.0 * x).sin();
            (
                x,
                780.0 - 120.0 * smooth(x, 9.8, 0.1) + 150.0 * smooth(x, 10.5, 0.12) + ripple,
            )
        })
        .collect();
    let torque: Vec<(f64, f64)> = t
        .iter()
        .map(|&x| {
            let spike = 2600.0 * (-((x - 10.52) / 0.06).powi(2)).exp();
            let dip = -1400.0 * (-((x - 9.8) / 0.12).powi(2)).exp();
            (
                x,
                3100.0 + spike + dip + 120.0 * (-(x - 10.52).abs() / 0.3).exp() * (55.0 * x).sin(),
            )
        })
        .collect();
    let jerk: Vec<(f64, f64)> = torque
        .windows(2)
        .map(|w| (w[1].0, (w[1].1 - w[0].1) * hz / 1000.0))
        .collect();
    vec![
        Panel {
            title: "Shaft speeds".into(),
            y_label: "speed (r/min)".into(),
            series: vec![
                Series {
                    name: "input".into(),
                    points: input,
                },
                Series {
                    name: "HM output".into(),
                    points: hm,
                },
                Series {
                    name: "output shaft".into(),
                    points: out,
                },
            ],
        },
        Panel {
            title: "Output torque".into(),
            y_label: "torque (Nm)".into(),
            series: vec![Series {
                name: "output torque".into(),
                points: torque,
            }],
        },
        Panel {
            title: "Impact".into(),
            y_label: "jerk (kNm/s)".into(),
            series: vec![Series {
                name: "dT/dt".into(),
                points: jerk,
            }],
        },
    ]
}

fn shift_markers() -> Vec<Marker> {
    vec![
        Marker {
            x: 10.0,
            label: "C1,C3 on".into(),
        },
        Marker {
            x: 9.5,
            label: "C6,C7 off".into(),
        },
        Marker {
            x: 10.5,
            label: "C2,C4 on".into(),
        },
        Marker {
            x: 10.5,
            label: "C5 off".into(),
        },
    ]
}

fn effects() -> Vec<MainEffects> {
    let ix = |index: &str, mean: f64, ks: [[f64; 3]; 3]| MainEffects {
        index: index.into(),
        mean,
        y_label: "K (level mean)".into(),
        factors: ["A (C1,C3)", "B (C2,C4)", "C (C6,C7)"]
            .iter()
            .zip(ks)
            .map(|(l, k)| FactorEffect {
                label: (*l).into(),
                k: k.to_vec(),
            })
            .collect(),
    };
    vec![
        ix(
            "speed drop Δn (r/min)",
            96.4,
            [[88.1, 95.0, 106.1], [120.3, 90.2, 78.7], [97.0, 96.1, 96.1]],
        ),
        ix(
            "impact j (m/s³)",
            11.27,
            [[9.8, 11.0, 13.0], [12.9, 11.1, 9.8], [10.2, 12.5, 11.1]],
        ),
        ix(
            "friction work W (kJ)",
            4.31,
            [[3.2, 4.1, 5.63], [4.4, 4.3, 4.23], [4.0, 4.6, 4.33]],
        ),
        ix(
            "shift time t (s)",
            1.52,
            [[1.41, 1.5, 1.65], [1.52, 1.52, 1.52], [1.6, 1.5, 1.46]],
        ),
    ]
}

/// Parses `svg` as XML and returns the trimmed text of every `<text>`.
fn texts(svg: &str) -> Vec<String> {
    let doc = match roxmltree::Document::parse(svg) {
        Ok(doc) => doc,
        Err(e) => panic!("not well-formed XML: {e}"),
    };
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_owned())
        .collect()
}

fn assert_has(texts: &[String], wanted: &[&str]) {
    for w in wanted {
        assert!(
            texts.iter().any(|t| t == w),
            "no <text> {w:?} among {texts:?}"
        );
    }
}

#[test]
fn time_plot_is_svg_with_titles_labels_legend_and_markers() {
    let svg = time_plot_with_markers(
        "F2N → F3P shift",
        "time (s)",
        &shift_panels(200.0),
        &shift_markers(),
        SIZE,
    )
    .expect("plot");
    let t = texts(&svg);
    assert_has(
        &t,
        &[
            "F2N → F3P shift",
            "time (s)",
            "Shaft speeds",
            "speed (r/min)",
            "Output torque",
            "torque (Nm)",
            "jerk (kNm/s)",
            "input",
            "HM output",
            "output shaft",
            "output torque",
            "dT/dt",
            "C6,C7 off",
            "C1,C3 on",
            "C2,C4 on, C5 off",
            "10",
            "2000",
        ],
    );
    // One polyline per series plus the dashed marker segments.
    assert!(svg.matches("<polyline").count() >= 5);
}

#[test]
fn main_effects_plot_is_svg_with_panels_levels_and_factor_labels() {
    let svg = main_effects_plot("Main effects, group 3", &effects(), SIZE).expect("plot");
    let t = texts(&svg);
    assert_has(
        &t,
        &[
            "Main effects, group 3",
            "speed drop Δn (r/min)",
            "impact j (m/s³)",
            "friction work W (kJ)",
            "shift time t (s)",
            "A (C1,C3)",
            "B (C2,C4)",
            "C (C6,C7)",
            "1",
            "2",
            "3",
            "grand mean 96.40",
            "K (level mean)",
        ],
    );
    // 4 panels × 3 factors × 3 levels.
    assert_eq!(svg.matches("<circle").count(), 36);
}

#[test]
fn output_is_byte_identical_for_identical_input() {
    let panels = shift_panels(1000.0);
    let a = time_plot_with_markers("t", "time (s)", &panels, &shift_markers(), SIZE);
    let b = time_plot_with_markers("t", "time (s)", &panels.clone(), &shift_markers(), SIZE);
    assert_eq!(a, b);
    let mut reversed = shift_markers();
    reversed.reverse();
    let c = time_plot_with_markers("t", "time (s)", &panels, &reversed, SIZE);
    // Marker order only matters for labels sharing one x.
    assert_ne!(a, c);
    assert_eq!(
        main_effects_plot("m", &effects(), SIZE),
        main_effects_plot("m", &effects(), SIZE)
    );
}

#[test]
fn long_traces_are_decimated_to_a_bounded_size() {
    // 10 s at 1 kHz: 10 001 points in each of five series.
    let panels: Vec<Panel> = shift_panels(10_000.0 / 6.0);
    let total: usize = panels
        .iter()
        .flat_map(|p| &p.series)
        .map(|s| s.points.len())
        .sum();
    assert!(total > 50_000, "{total}");
    let svg = time_plot("long", "time (s)", &panels, SIZE).expect("plot");
    // About 75 kB; undecimated it would be over 400 kB.
    assert!(svg.len() < 150_000, "{} bytes", svg.len());
    texts(&svg);
    // The coarse trace is not decimated, and draws the same curves.
    let coarse = time_plot("long", "time (s)", &shift_panels(100.0), SIZE).expect("plot");
    assert_eq!(
        svg.matches("<polyline").count(),
        coarse.matches("<polyline").count()
    );
    // Every polyline of the long trace stays within 4 points per pixel column.
    for line in svg.split("<polyline").skip(1) {
        let points = line
            .split("points=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .unwrap_or("");
        assert!(points.split_whitespace().count() <= 4 * 900);
    }
}

fn one(points: Vec<(f64, f64)>) -> Vec<Panel> {
    vec![Panel {
        title: "p".into(),
        y_label: "y".into(),
        series: vec![Series {
            name: "s".into(),
            points,
        }],
    }]
}

#[test]
fn bad_input_is_an_error_naming_the_place() {
    let e = |r: Result<String, PlotError>| r.expect_err("must fail").to_string();
    assert_eq!(
        e(time_plot("t", "x", &[], SIZE)),
        "nothing to plot: no panels"
    );
    let mut panels = one(vec![]);
    assert!(e(time_plot("t", "x", &panels, SIZE)).contains("series \"s\" has no points"));
    panels[0].series.clear();
    assert!(e(time_plot("t", "x", &panels, SIZE)).contains("panel 1 \"p\" has no series"));

    let nan = e(time_plot(
        "t",
        "x",
        &one(vec![(0.0, 1.0), (1.0, f64::NAN)]),
        SIZE,
    ));
    assert_eq!(
        nan,
        "non-finite value in panel 1 \"p\", series \"s\", point 1 (x = 1, y = NaN)"
    );
    let inf = e(time_plot("t", "x", &one(vec![(f64::INFINITY, 1.0)]), SIZE));
    assert!(inf.contains("point 0 (x = inf"), "{inf}");
    let huge = e(time_plot("t", "x", &one(vec![(0.0, 1e300)]), SIZE));
    assert!(huge.starts_with("value out of plottable range"), "{huge}");
    let marker = e(time_plot_with_markers(
        "t",
        "x",
        &one(vec![(0.0, 1.0)]),
        &[Marker {
            x: f64::NAN,
            label: "C1".into(),
        }],
        SIZE,
    ));
    assert!(marker.contains("marker 0 \"C1\""), "{marker}");

    let ok = one(vec![(0.0, 1.0), (1.0, 2.0)]);
    assert!(matches!(
        time_plot("t", "x", &ok, (0, 0)),
        Err(PlotError::CanvasTooSmall { width: 0, .. })
    ));
    assert!(matches!(
        time_plot("t", "x", &ok, (300, 90)),
        Err(PlotError::CanvasTooSmall { .. })
    ));
    assert!(matches!(
        time_plot("t", "x", &ok, (100_000, 500)),
        Err(PlotError::CanvasTooLarge { .. })
    ));
}

#[test]
fn bad_main_effects_are_errors_naming_the_place() {
    let e = |ix: &[MainEffects], size| {
        main_effects_plot("m", ix, size)
            .expect_err("must fail")
            .to_string()
    };
    assert_eq!(e(&[], SIZE), "nothing to plot: no indices");
    let mut ix = effects();
    ix[1].factors[2].k[1] = f64::NEG_INFINITY;
    assert_eq!(
        e(&ix, SIZE),
        "non-finite value in index 2 \"impact j (m/s³)\", factor \"C (C6,C7)\", level 2 (K = -inf)"
    );
    let mut ix = effects();
    ix[0].mean = f64::NAN;
    assert!(e(&ix, SIZE).contains("grand mean"));
    let mut ix = effects();
    ix[3].factors[0].k.clear();
    assert!(e(&ix, SIZE).contains("factor \"A (C1,C3)\" has no levels"));
    let mut ix = effects();
    ix[0].factors.clear();
    assert!(e(&ix, SIZE).contains("has no factors"));
    assert!(e(&effects(), (0, 500)).starts_with("canvas 0x500 px is too small"));
}

#[test]
fn awkward_but_valid_input_renders() {
    let cases: Vec<Vec<Panel>> = vec![
        one(vec![(1.0, 5.0)]),
        one(vec![(0.0, 3.0), (1.0, 3.0), (2.0, 3.0)]),
        one(vec![(2.0, 0.0), (2.0, 0.0)]),
        one(vec![(0.0, -1e15), (1.0, 1e15)]),
        one(vec![(0.0, 1e-300), (1e-300, 2e-300)]),
        one(vec![(0.0, 1.0), (1.0, 1.0 + 1e-13)]),
        one((0..5000)
            .rev()
            .map(|i| (f64::from(i), f64::from(i % 7)))
            .collect()),
        vec![Panel {
            title: "control\u{0}chars <&> \"quoted\"".into(),
            y_label: "\u{7}bell".into(),
            series: (0..30)
                .map(|i| Series {
                    name: format!("a very long series name number {i} that will not fit"),
                    points: vec![(0.0, f64::from(i)), (1.0, f64::from(i) + 1.0)],
                })
                .collect(),
        }],
    ];
    let markers = [
        Marker {
            x: -5.0,
            label: "outside".into(),
        },
        Marker {
            x: 0.5,
            label: String::new(),
        },
        Marker {
            x: 0.5,
            label: "\u{1b}[31mred".into(),
        },
    ];
    for (i, panels) in cases.iter().enumerate() {
        let svg = time_plot_with_markers("", "", panels, &markers, (420, 300))
            .unwrap_or_else(|e| panic!("case {i}: {e}"));
        let t = texts(&svg);
        assert!(!t.iter().any(|s| s == "outside"), "case {i}");
    }
    let flat = vec![MainEffects {
        index: "flat".into(),
        mean: 0.0,
        y_label: "K (level mean)".into(),
        factors: vec![FactorEffect {
            label: "A".into(),
            k: vec![0.0],
        }],
    }];
    texts(&main_effects_plot("", &flat, (300, 200)).expect("flat"));
    let many: Vec<MainEffects> = (0..7)
        .map(|i| MainEffects {
            index: format!("index {i}"),
            mean: 1.0,
            y_label: "K (level mean)".into(),
            factors: vec![FactorEffect {
                label: "a factor label far too long for its two levels".into(),
                k: vec![1.0, 2.0],
            }],
        })
        .collect();
    texts(&main_effects_plot("seven", &many, (1200, 900)).expect("seven"));
}

#[test]
fn example_plots_render() {
    let time = time_plot_with_markers(
        "F2N → F3P shift: C1,C3 at 10.0 s, C2,C4 at 10.5 s, C6,C7 at 9.5 s",
        "time (s)",
        &shift_panels(1000.0),
        &shift_markers(),
        SIZE,
    )
    .expect("time plot");
    let effects = main_effects_plot(
        "Main effects of the switching times, group 3 (L9)",
        &effects(),
        (1000, 700),
    )
    .expect("main effects");
    texts(&time);
    texts(&effects);
    if let Some(dir) = std::env::var_os("HMCVT_PLOT_EXAMPLES") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).expect("example dir");
        std::fs::write(dir.join("shift.svg"), &time).expect("write");
        std::fs::write(dir.join("main-effects.svg"), &effects).expect("write");
    }
}

/// A title longer than the canvas wraps onto lines that fit it (0.6 em per
/// character at 16 px, 12 px margins), in the stacked and the main-effects
/// plots alike; a title that fits stays one line.
#[test]
fn long_titles_wrap_instead_of_leaving_the_canvas() {
    let long = "F2(N) → F3(P): planetary clutches C1–C4 in an L27 with the interactions C1×C2 and C1×C3: interactions";
    let levels: Vec<String> = ["1", "2", "3"].map(String::from).to_vec();
    let panels = vec![Panel {
        title: "p".into(),
        y_label: "y".into(),
        series: vec![Series {
            name: "A1".into(),
            points: vec![(1.0, 10.0), (2.0, 30.0), (3.0, 20.0)],
        }],
    }];
    let stacked = texts(&level_plot(long, "level", &levels, &panels, (900, 400)).unwrap());
    let effects = texts(&main_effects_plot(long, &effects(), (900, 760)).unwrap());
    for t in [&stacked, &effects] {
        let lines: Vec<&String> = t
            .iter()
            .filter(|l| l.chars().count() > 8 && long.contains(l.as_str()))
            .collect();
        assert!(lines.len() >= 2, "{t:?}");
        for l in &lines {
            assert!(l.chars().count() as f64 * 0.6 * 16.0 <= 900.0 - 24.0, "{l}");
        }
        let joined: Vec<&str> = lines.iter().map(|l| l.as_str()).collect();
        assert_eq!(joined.join(" "), long);
    }
    let short = texts(&level_plot("short", "level", &levels, &panels, (900, 400)).unwrap());
    assert_eq!(short.iter().filter(|t| *t == "short").count(), 1);
    // A level axis has a tick per level and no other.
    for l in ["1", "2", "3"] {
        assert!(stacked.iter().any(|t| t == l), "{stacked:?}");
    }
    assert!(
        !stacked
            .iter()
            .any(|t| ["1.5", "1.50", "2.5", "2.50"].contains(&t.as_str())),
        "{stacked:?}"
    );
}
