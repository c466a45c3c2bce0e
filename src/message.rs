//! Message text shared by every module that echoes a learner's input back in an error.

/// At most 60 characters of a value, for a message (a longer one ends in "…").
pub fn shown(text: &str) -> String {
    let cut: String = text.chars().take(60).collect();
    if cut.len() < text.len() {
        format!("{cut}…")
    } else {
        cut
    }
}
