//! The firmware the user flashes speaks the protocol module's keywords, and only those.

use acotc::robot::protocol::KEYWORDS;

fn keywords_in(src: &str) -> Vec<String> {
    // Protocol keywords appear in the firmware as `"KEYWORD"` or `,KEYWORD` inside string literals;
    // the firmware marks each with a comment tag `'KW:NAME` (PBASIC) or `// KW:NAME` (Arduino).
    let mut out = Vec::new();
    for line in src.lines() {
        let mut rest = line;
        while let Some(i) = rest.find("KW:") {
            let tail = &rest[i + 3..];
            let kw: String = tail.chars().take_while(|c| c.is_ascii_uppercase()).collect();
            if !kw.is_empty() {
                out.push(kw);
            }
            rest = tail;
        }
    }
    out
}

fn check(path: &str) {
    let src = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let kws = keywords_in(&src);
    assert!(kws.len() >= 10, "{path}: only {} keyword tags found", kws.len());
    for kw in &kws {
        assert!(KEYWORDS.contains(&kw.as_str()), "{path} uses keyword {kw}, unknown to the protocol module");
        assert!(
            src.contains(&format!("\"{kw}")) || src.contains(&format!(",{kw}")) || src.contains(&format!("\"{kw}\"")),
            "{path}: tag {kw} without the keyword in a string"
        );
    }
    // Every keyword the robot must handle or send is there.
    for kw in ["HELLO", "POSE", "NEXT", "REACHED", "OBST", "DONE", "WELCOME", "ROUTE", "WP", "GO", "STOP", "SETPOSE"] {
        assert!(kws.iter().any(|k| k == kw), "{path} does not use {kw}");
    }
}

#[test]
fn boebot_bs2_uses_only_protocol_keywords() {
    check(concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/boebot_eb500.bs2"));
}

#[test]
fn shieldbot_uses_only_protocol_keywords() {
    check(concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/shieldbot/shieldbot.ino"));
}
