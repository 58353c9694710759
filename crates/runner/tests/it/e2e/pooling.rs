//! ANOVA pooling in `hmcvt run`: the design's `pooling` or `--pooling`,
//! printed with who set it in the report header, so the study's saturated
//! L9s can get a confidence interval.

use serde_json::{Value, json};

use crate::e2e::{input_error, ok, root};

/// The study's planetary L9 (four factors: no free column) with `edit`.
fn planetary(name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let text = std::fs::read_to_string(root().join("designs/f2n-f3p-planetary-l9.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("published");
    edit(&mut v);
    let dir = std::env::temp_dir().join(format!("hmcvt-e2e-pooling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p.display().to_string()
}

fn lines<'a>(text: &'a str, start: &str) -> Vec<&'a str> {
    text.lines().filter(|l| l.starts_with(start)).collect()
}

#[test]
fn run_pools_as_the_design_or_the_command_line_says_and_prints_the_rule() {
    // Saturated and unpooled: no interval, and the header says why.
    let plain = ok(&["run", "designs/f2n-f3p-planetary-l9.json"]);
    assert_eq!(
        lines(&plain, "ANOVA pooling"),
        [
            "ANOVA pooling (the default, none; \"pooling\" in a design or --pooling sets it): none, the error is the blank and unassigned columns"
        ]
    );
    assert!(
        lines(&plain, "prediction at")
            .iter()
            .all(|l| l.contains("no interval: the ANOVA has no error degrees of freedom")),
        "{plain}"
    );

    let p = planetary("pooled.json", |v| {
        v["pooling"] = json!("below_error_mean_square")
    });
    let pooled = ok(&["run", &p]);
    assert_eq!(
        lines(&pooled, "ANOVA pooling"),
        [
            "ANOVA pooling (from the design): below_error_mean_square, a factor whose mean square is below the error's joins the error (Taguchi's rule)"
        ]
    );
    let predictions = lines(&pooled, "prediction at");
    assert_eq!(predictions.len(), 4);
    assert!(
        predictions.iter().all(|l| l.contains("(95 % CI [")),
        "{predictions:#?}"
    );
    let r: Value = serde_json::from_str(&ok(&["run", &p, "--format", "json"])).unwrap();
    let options = &r["analysis"]["options"];
    assert_eq!(options["pooling"], "below_error_mean_square");
    assert_eq!(options["pooling_from"], "design");
    for ix in r["confirmation"]["indices"].as_array().unwrap() {
        assert!(ix["verdict"]["interval"].is_array(), "{ix}");
    }

    // The command line wins over the design.
    let over = ok(&["run", &p, "--pooling", "smallest-half"]);
    assert_eq!(
        lines(&over, "ANOVA pooling"),
        [
            "ANOVA pooling (--pooling): smallest_until_half, the smallest factors join the error while it has at most half the degrees of freedom (Roy's rule)"
        ]
    );

    let bad = planetary("bad.json", |v| v["pooling"] = json!("sometimes"));
    input_error(
        &["run", &bad],
        "bad.json: pooling: unknown variant `sometimes`",
    );
}
