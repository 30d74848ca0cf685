//! The firmware the user flashes speaks the protocol module's keywords, and only those, in the
//! protocol's version, and sends every request with the protocol's number of fields.

use acotc::robot::protocol::{Frame, FromRobot, KEYWORDS, Message, RobotState, SideReadings, VERSION, encode};

/// How many fields each request keyword carries, from the protocol module itself.
fn request_fields(kw: &str) -> usize {
    let msg = match kw {
        "HELLO" => FromRobot::Hello { version: 1, name: "X".into() },
        "POSE" => FromRobot::Pose { x_cm: 0, y_cm: 0, heading_deg: 0, state: RobotState::Idle },
        "NEXT" => FromRobot::Next { route: 0, index: 0 },
        "REACHED" => FromRobot::Reached { route: 0, index: 0, x_cm: 0, y_cm: 0 },
        "OBST" => FromRobot::Obstacle { x_cm: 0, y_cm: 0 },
        "DONE" => FromRobot::Done { route: 0 },
        "ERR" => FromRobot::Error { code: 0 },
        "SIDE" => FromRobot::Side(SideReadings { x_cm: 0, y_cm: 0, heading_deg: 0, left_cm: None, right_cm: Some(0) }),
        other => panic!("{other} is not a request"),
    };
    assert_eq!(msg.keyword(), kw);
    // "$0,KW,f1,…,fn*HH": the commas after the sequence number's.
    encode(&Frame { seq: 0, msg }).matches(',').count() - 1
}

/// The commas inside the string literals of `line` (a C++ line: `"…"` pieces).
fn literal_commas(line: &str) -> usize {
    line.split('"').skip(1).step_by(2).map(|lit| lit.matches(',').count()).sum()
}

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
    for kw in
        ["HELLO", "POSE", "NEXT", "REACHED", "OBST", "DONE", "SIDE", "WELCOME", "ROUTE", "WP", "GO", "STOP", "SETPOSE"]
    {
        assert!(kws.iter().any(|k| k == kw), "{path} does not use {kw}");
    }
}

const BS2: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/boebot_eb500.bs2");
const INO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/firmware/shieldbot/shieldbot.ino");

#[test]
fn boebot_bs2_uses_only_protocol_keywords() {
    check(BS2);
}

#[test]
fn shieldbot_uses_only_protocol_keywords() {
    check(INO);
}

#[test]
fn the_firmwares_speak_the_protocol_version() {
    let bs2 = std::fs::read_to_string(BS2).expect("the BS2 firmware");
    let v = bs2.lines().find_map(|l| l.trim().strip_prefix("Version")).expect("a Version constant");
    assert_eq!(v.split_whitespace().take(2).collect::<Vec<_>>(), ["CON", &VERSION.to_string()], "BS2: {v}");
    let ino = std::fs::read_to_string(INO).expect("the Shield-Bot firmware");
    assert!(ino.contains(&format!("const int VERSION = {VERSION};")), "the Shield-Bot's VERSION is not {VERSION}");
}

/// The BS2 sends each request in one `CASE` of `SendRequest`: the keyword with `PutField` (a
/// comma and the word), then each field after a `PutComma` (or, for a word, a `PutField`).
#[test]
fn boebot_bs2_requests_have_the_protocol_fields() {
    let src = std::fs::read_to_string(BS2).expect("the BS2 firmware");
    // The keyword of each DATA label: `KwSide DATA "SIDE", 0`.
    let label = |name: &str| {
        src.lines().find_map(|l| {
            let mut w = l.split_whitespace();
            (w.next() == Some(name) && w.next() == Some("DATA"))
                .then(|| w.next().map(|s| s.trim_matches([',', '"'])))?
        })
    };
    let body = src.split("SendRequest:").nth(1).and_then(|s| s.split("ENDSELECT").next()).expect("SendRequest");
    let mut seen = Vec::new();
    for case in body.split("\n    CASE").skip(1) {
        let kw_label = case
            .split("ptr = ")
            .nth(1)
            .and_then(|s| s.split(':').next())
            .unwrap_or_else(|| panic!("a CASE without a keyword: {case}"));
        let kw = label(kw_label.trim()).unwrap_or_else(|| panic!("no DATA for {kw_label}"));
        let fields = case.matches("GOSUB PutComma").count() + case.matches("GOSUB PutField").count() - 1;
        assert_eq!(fields, request_fields(kw), "BS2 sends {kw} with {fields} fields");
        seen.push(kw.to_string());
    }
    for kw in ["HELLO", "POSE", "NEXT", "REACHED", "OBST", "DONE", "SIDE"] {
        assert!(seen.iter().any(|k| k == kw), "SendRequest has no CASE for {kw}: {seen:?}");
    }
}

/// The Shield-Bot builds each request on one line tagged with its keyword: the commas of its
/// string literals separate the fields.
#[test]
fn shieldbot_requests_have_the_protocol_fields() {
    let src = std::fs::read_to_string(INO).expect("the Shield-Bot firmware");
    for kw in ["HELLO", "POSE", "NEXT", "REACHED", "OBST", "DONE", "SIDE"] {
        let line = src
            .lines()
            .find(|l| l.contains(&format!("\"{kw},")) && l.contains(&format!("KW:{kw}")))
            .unwrap_or_else(|| panic!("no line builds {kw}"));
        let code = line.split("//").next().unwrap_or_default();
        assert_eq!(literal_commas(code), request_fields(kw), "the Shield-Bot sends {kw} with other fields: {line}");
    }
}
