//! The HTML reports in a real browser: headless Chromium loads each page
//! from disk and the test finds no console error and no request but the
//! page itself, every figure drawn with a size and no plot text outside
//! its plot, every table present with rows and a caption, no horizontal
//! overflow, and a screenshot that is the viewport's size, not blank, and
//! dark under `prefers-color-scheme: dark`.
//!
//! Chromium is the Debian package (`/usr/bin/chromium`, or
//! `$HMCVT_CHROMIUM`); `.ci/run` installs it. Without it the test fails:
//! it never skips. Screenshots are saved under the target's test
//! directory (`browser/`); with `HMCVT_SCREENSHOTS=DIR` also the whole
//! of every page, in slices, into DIR.

mod cdp;

use std::path::{Path, PathBuf};
use std::process::Command;

use cdp::{Browser, TempDir};
use serde_json::Value;

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 900;

fn hmcvt(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_hmcvt"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "hmcvt {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What the page's DOM says of itself.
const INSPECT: &str = r#"(() => {
  const box = e => { const r = e.getBoundingClientRect(); return [r.width, r.height]; };
  const figures = [...document.querySelectorAll('figure')].map(f => {
    const s = f.querySelector('svg');
    const cap = f.querySelector('figcaption');
    const p = s ? s.getBoundingClientRect() : null;
    const outside = s ? [...s.querySelectorAll('text')].filter(t => {
      const b = t.getBoundingClientRect();
      return b.width > 0 && (b.left < p.left - 1 || b.top < p.top - 1 ||
        b.right > p.right + 1 || b.bottom > p.bottom + 1);
    }).map(t => t.textContent.trim()) : [];
    return { size: s ? box(s) : [0, 0], alt: s ? (s.getAttribute('aria-label') || '') : '',
             caption: cap ? cap.textContent : '', outside };
  });
  const tables = [...document.querySelectorAll('table')].map(t => {
    const id = t.getAttribute('aria-labelledby');
    const c = id && document.getElementById(id);
    return { rows: t.tBodies.length ? t.tBodies[0].rows.length : 0, size: box(t),
             caption: c ? c.textContent : '',
             head: [...t.querySelectorAll('thead th')].map(h => h.textContent) };
  });
  const overflow = [...document.querySelectorAll('.scroll')]
    .filter(d => d.scrollWidth > d.clientWidth + 1)
    .map(d => { const c = d.previousElementSibling; return c ? c.textContent : '(no caption)'; });
  return { figures, tables, overflow,
           headings: [...document.querySelectorAll('h1, h2, h3, h4')].map(h => h.textContent),
           width: document.documentElement.scrollWidth,
           height: document.documentElement.scrollHeight };
})()"#;

/// PNG → (width, height, RGB pixels).
fn decode(png_bytes: &[u8]) -> (u32, u32, Vec<[u8; 3]>) {
    let mut r = png::Decoder::new(std::io::Cursor::new(png_bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let step = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(step)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, px)
}

/// Loose checks of a screenshot: the viewport's size, not one colour, and
/// the background light or dark. Returns the mean luminance.
fn check_screenshot(name: &str, png_bytes: &[u8], dark: bool) -> f64 {
    let (w, h, px) = decode(png_bytes);
    assert_eq!((w, h), (WIDTH, HEIGHT), "{name}: screenshot size");
    let bg = px[0];
    let differ = px.iter().filter(|p| **p != bg).count() as f64 / px.len() as f64;
    assert!(
        differ > 0.03,
        "{name}: the screenshot is nearly blank ({:.1} % of pixels differ from the background)",
        differ * 100.0
    );
    let mut colours: Vec<[u8; 3]> = px.clone();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 50, "{name}: only {} colours", colours.len());
    let lum = |p: &[u8; 3]| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64;
    let bg_lum = lum(&bg);
    if dark {
        assert!(
            bg_lum < 60.0,
            "{name}: dark scheme, background luminance {bg_lum}"
        );
    } else {
        assert!(
            bg_lum > 200.0,
            "{name}: light scheme, background luminance {bg_lum}"
        );
    }
    px.iter().map(lum).sum::<f64>() / px.len() as f64
}

/// Opens `page` and checks it; `tables` and `figures` are how many it must
/// show, `expect` texts its captions and headings must contain.
fn check_page(b: &mut Browser, name: &str, page: &Path, figures: usize, expect: &[&str]) {
    let source = std::fs::read_to_string(page).unwrap();
    b.color_scheme("light");
    b.open(page);
    let errors = b.errors();
    assert!(errors.is_empty(), "{name}: {errors:#?}");
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let other: Vec<String> = b
        .requests()
        .into_iter()
        .filter(|u| *u != url && !u.starts_with("data:"))
        .collect();
    assert!(
        other.is_empty(),
        "{name}: requests beyond the page: {other:?}"
    );
    let v: Value = b.eval(INSPECT);

    let figs = v["figures"].as_array().unwrap();
    assert_eq!(figs.len(), figures, "{name}: figures");
    assert_eq!(
        figs.len(),
        source.matches("<svg ").count(),
        "{name}: every SVG is in a figure"
    );
    for (k, f) in figs.iter().enumerate() {
        let (w, h) = (
            f["size"][0].as_f64().unwrap(),
            f["size"][1].as_f64().unwrap(),
        );
        assert!(
            w > 300.0 && h > 150.0,
            "{name}: figure {k} is {w}×{h} px: {}",
            f["caption"]
        );
        assert!(
            !f["alt"].as_str().unwrap().is_empty(),
            "{name}: figure {k} has no alt text"
        );
        assert!(
            !f["caption"].as_str().unwrap().is_empty(),
            "{name}: figure {k} has no caption"
        );
        assert_eq!(
            f["outside"],
            Value::Array(vec![]),
            "{name}: figure {k}: text outside the plot"
        );
    }
    let tables = v["tables"].as_array().unwrap();
    assert_eq!(
        tables.len(),
        source.matches("<table").count(),
        "{name}: tables"
    );
    for (k, t) in tables.iter().enumerate() {
        let cap = t["caption"].as_str().unwrap();
        assert!(!cap.is_empty(), "{name}: table {k} has no caption");
        assert!(
            t["rows"].as_u64().unwrap() > 0,
            "{name}: table {k} ({cap}) has no rows"
        );
        let (w, h) = (
            t["size"][0].as_f64().unwrap(),
            t["size"][1].as_f64().unwrap(),
        );
        assert!(w > 0.0 && h > 0.0, "{name}: table {k} ({cap}) is not drawn");
    }
    let text: Vec<String> = tables
        .iter()
        .map(|t| t["caption"].as_str().unwrap().to_string())
        .chain(
            v["headings"]
                .as_array()
                .unwrap()
                .iter()
                .map(|h| h.as_str().unwrap().to_string()),
        )
        .collect();
    for e in expect {
        assert!(
            text.iter().any(|t| t.contains(e)),
            "{name}: no caption or heading with {e:?}"
        );
    }
    assert_eq!(
        v["overflow"],
        Value::Array(vec![]),
        "{name}: tables wider than the page at {WIDTH} px"
    );
    assert!(
        v["width"].as_f64().unwrap() <= WIDTH as f64,
        "{name}: the page scrolls sideways"
    );

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("browser");
    std::fs::create_dir_all(&dir).unwrap();
    let light = b.screenshot(None);
    let light_lum = check_screenshot(name, &light, false);
    std::fs::write(dir.join(format!("{name}-light.png")), &light).unwrap();
    if let Some(all) = std::env::var_os("HMCVT_SCREENSHOTS") {
        let all = PathBuf::from(all);
        std::fs::create_dir_all(&all).unwrap();
        let height = v["height"].as_f64().unwrap();
        let mut y = 0.0;
        let mut k = 0;
        while y < height {
            let h = (height - y).min(2400.0);
            let png = b.screenshot(Some((0.0, y, WIDTH as f64, h)));
            std::fs::write(all.join(format!("{name}-{k:02}.png")), png).unwrap();
            y += h;
            k += 1;
        }
    }
    // It prints: a PDF of more pages than one for a page taller than one.
    let pdf = b.pdf();
    assert!(pdf.starts_with(b"%PDF"), "{name}: no PDF");
    // The page count: the largest `/Count N` of the page tree.
    let pages = pdf
        .windows(7)
        .enumerate()
        .filter(|(_, w)| *w == b"/Count ")
        .filter_map(|(i, _)| {
            let digits: Vec<u8> = pdf[i + 7..]
                .iter()
                .take_while(|c| c.is_ascii_digit())
                .copied()
                .collect();
            String::from_utf8(digits).ok()?.parse::<usize>().ok()
        })
        .max()
        .unwrap_or(0);
    let tall = v["height"].as_f64().unwrap() > 2.0 * HEIGHT as f64;
    assert!(!tall || pages > 2, "{name}: printed on {pages} pages");
    std::fs::write(dir.join(format!("{name}.pdf")), &pdf).unwrap();
    b.color_scheme("dark");
    let dark = b.screenshot(None);
    let dark_lum = check_screenshot(name, &dark, true);
    std::fs::write(dir.join(format!("{name}-dark.png")), &dark).unwrap();
    assert!(dark_lum < light_lum, "{name}: the dark page is not darker");
}

#[test]
fn the_html_reports_load_and_draw_in_chromium() {
    let tmp = TempDir::new("browser");
    let t = |p: &str| tmp.0.join(p).display().to_string();
    let mut b = Browser::start(WIDTH, HEIGHT);

    // The checks see what they look for: a page with a console error, a
    // missing image and a request beyond itself.
    let bad = tmp.0.join("bad.html");
    std::fs::write(
        &bad,
        "<!DOCTYPE html><title>bad</title><img src=\"missing.png\" alt=\"\"><script>console.error('broken')</script>",
    )
    .unwrap();
    b.open(&bad);
    let errors = b.errors().join("\n");
    assert!(errors.contains("console error"), "{errors}");
    assert!(errors.contains("failed request"), "{errors}");
    assert!(b.requests().iter().any(|u| u.ends_with("/missing.png")));

    hmcvt(&["reproduce", "--out-dir", &t("reports"), "--jobs", "2"]);
    let svgs = std::fs::read_dir(tmp.0.join("reports"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    check_page(
        &mut b,
        "reproduce",
        &tmp.0.join("reports/index.html"),
        svgs,
        &[
            "Conclusions",
            "The study's conclusions, this model's and the uncalibrated reference's",
            "Tables 3–6",
            "Table 7",
            "Tables 8–9",
            "Table 10",
            "Table 11",
            "Table 12",
            "Figure 11",
            "ANOVA of index IV",
            "Comprehensive balance",
            "Confirmation run",
            "The study's own errors",
        ],
    );

    hmcvt(&[
        "run",
        "designs/f2n-f3p-bench.json",
        "--html",
        &t("bench.html"),
        "--out",
        &t("bench.txt"),
    ]);
    check_page(
        &mut b,
        "run",
        &tmp.0.join("bench.html"),
        3,
        &["Runs", "Beside the study"],
    );

    hmcvt(&[
        "run",
        "designs/continuous-fig11.json",
        "--html",
        &t("continuous.html"),
        "--out",
        &t("continuous.txt"),
    ]);
    check_page(
        &mut b,
        "continuous",
        &tmp.0.join("continuous.html"),
        1,
        &["Range changes"],
    );

    hmcvt(&["sweep", "designs/sweeps/small.json", "--out", &t("sweep")]);
    check_page(
        &mut b,
        "sweep",
        &tmp.0.join("sweep/report.html"),
        1,
        &[
            "Conclusions",
            "The optimum over the grid",
            "Optima over the grid",
        ],
    );

    let cal = serde_json::json!({
        "name": "browser",
        "parameters": [
            { "path": "load.vehicle.mass_kg", "min": 1000.0, "max": 9000.0, "scale": "log" }
        ],
        "targets": [ { "design": root().join("designs/f2n-f3p-bench.json") } ],
        "validation": [ { "design": root().join("designs/fh-f1p-bench.json") } ],
        "budget": { "evaluations": 8 },
        "optimizer": { "seed": 1, "population": 4 }
    });
    std::fs::write(tmp.0.join("cal.json"), cal.to_string()).unwrap();
    hmcvt(&["calibrate", &t("cal.json"), "--out", &t("cal")]);
    check_page(
        &mut b,
        "calibrate",
        &tmp.0.join("cal/report.html"),
        1,
        &["Parameters", "Targets (fitted)", "Held out (validation)"],
    );
}
