//! Rendering: the minijinja template (strict: a value missing from the results is an error naming
//! it) to Markdown, then Markdown to one self-contained HTML file with every SVG figure inlined.

use crate::error::{Error, Result};
use std::collections::BTreeMap;

/// Render the Markdown report from a context value.
pub fn markdown(template: &str, context: &serde_json::Value) -> Result<String> {
    let mut env = minijinja::Environment::new();
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.add_template("report.md", template)
        .map_err(|e| Error::Output {
            file: "report.md.j2".into(),
            what: e.to_string(),
        })?;
    let t = env.get_template("report.md").map_err(|e| Error::Output {
        file: "report.md.j2".into(),
        what: e.to_string(),
    })?;
    t.render(context).map_err(|e| {
        // Name the expression: quote the template line the error points at.
        let at = e
            .line()
            .and_then(|l| template.lines().nth(l.saturating_sub(1)))
            .map(str::trim)
            .unwrap_or("");
        Error::Output {
            file: "report.md".into(),
            what: format!(
                "{e}; template line: {at:?} (a value it needs is missing from the results)"
            ),
        }
    })
}

/// Markdown → self-contained HTML. Images whose file name is a key of `svgs` are replaced by the
/// inline SVG inside a `<figure>` with its caption.
pub fn html(title: &str, md: &str, svgs: &BTreeMap<String, String>) -> String {
    use pulldown_cmark::{Options, Parser, html::push_html};
    let mut body = String::new();
    push_html(&mut body, Parser::new_ext(md, Options::ENABLE_TABLES));
    let mut out = String::with_capacity(body.len() + svgs.values().map(String::len).sum::<usize>());
    let mut rest = body.as_str();
    while let Some(k) = rest.find("<img src=\"") {
        out.push_str(&rest[..k]);
        let after = &rest[k + 10..];
        let end = after.find("/>").map(|e| e + 2).unwrap_or(after.len());
        let tag = &after[..end];
        let src = &tag[..tag.find('"').unwrap_or(0)];
        let alt = tag
            .split("alt=\"")
            .nth(1)
            .and_then(|a| a.split('"').next())
            .unwrap_or("");
        let name = src.rsplit('/').next().unwrap_or(src);
        match svgs.get(name) {
            Some(svg) => {
                out.push_str("<figure>");
                out.push_str(
                    svg.trim_start_matches("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
                        .trim(),
                );
                out.push_str(&format!("<figcaption>{alt}</figcaption></figure>"));
            }
            None => out.push_str(&rest[k..k + 10 + end]),
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\nbody {{ font-family: sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; line-height: 1.45; }}\ntable {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}\nth, td {{ border: 1px solid #ccc; padding: 0.3em 0.6em; vertical-align: top; }}\nth {{ background: #e8eef6; }}\nfigure {{ margin: 1.5em 0; }} figure svg {{ max-width: 100%; height: auto; }}\nfigcaption {{ font-style: italic; }}\ncode {{ font-size: 0.85em; }}\n</style>\n</head>\n<body>\n{out}</body>\n</html>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_value_fails_and_names_it() {
        let e = markdown(
            "UCS {{ results.ucs_mpa }} MPa",
            &serde_json::json!({"results": {}}),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("results.ucs_mpa"), "{e}");
        let ok = markdown(
            "UCS {{ results.ucs_mpa }} MPa",
            &serde_json::json!({"results": {"ucs_mpa": "72.1"}}),
        )
        .unwrap();
        assert_eq!(ok, "UCS 72.1 MPa");
    }

    #[test]
    fn svgs_are_inlined_with_their_caption() {
        let svgs = BTreeMap::from([("a.svg".to_string(), "<svg><rect/></svg>".to_string())]);
        let h = html(
            "t",
            "![Fig 1: x](../../figures/q/a.svg)\n\n![other](b.svg)\n",
            &svgs,
        );
        assert!(
            h.contains("<figure><svg><rect/></svg><figcaption>Fig 1: x</figcaption></figure>"),
            "{h}"
        );
        assert!(h.contains("<img src=\"b.svg\""), "{h}");
    }
}
