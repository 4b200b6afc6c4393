//! The fields of a line, split by [`Fields`]:
//! - comma, semicolon and tab: a line with a quote by `csv-core`'s reader
//!   (RFC 4180 quoting: a quoted field may hold the delimiter, `""` inside
//!   quotes is a quote), one line at a time, so that line numbers, comment
//!   lines and the header search stay the reader's own; a line without one
//!   (nearly every data line) at each delimiter, which is what `csv-core`
//!   does with it, several times faster;
//! - whitespace: runs of spaces or tabs count once, and a field that opens
//!   with a quote runs to its closing quote (`"x (mm)" "r (mm)"`).
//!
//! Every field is then trimmed, a quote pair left around it (`; "x"`,
//! written with a space before the quote) is stripped, and trailing empty
//! fields (`0,1,,`) are dropped. No allocation per line once the buffers
//! have grown to the longest line.

use super::options::Delimiter;
use csv_core::{ReadRecordResult, Reader, ReaderBuilder, Terminator};

/// `f` trimmed, with one pair of surrounding quotes removed.
pub(super) fn strip_quotes(f: &str) -> &str {
    let f = f.trim();
    f.strip_prefix('"')
        .and_then(|g| g.strip_suffix('"'))
        .map_or(f, str::trim)
}

/// A line splitter for one delimiter, reusing its buffers from line to line.
pub(super) struct Fields {
    /// The delimiter and `csv-core`'s reader (None for whitespace).
    reader: Option<(u8, Reader)>,
    /// `csv-core`'s unescaped output.
    out: Vec<u8>,
    /// `csv-core`'s field ends in `out`.
    ends: Vec<usize>,
    /// The unescaped line.
    text: String,
    /// Byte ranges of the fields in `text`, trimmed and unquoted.
    spans: Vec<(usize, usize)>,
}

impl Fields {
    /// A splitter for `d`.
    pub(super) fn new(d: Delimiter) -> Fields {
        let byte = match d {
            Delimiter::Comma => Some(b','),
            Delimiter::Semicolon => Some(b';'),
            Delimiter::Tab => Some(b'\t'),
            Delimiter::Whitespace => None,
        };
        Fields {
            // The text is split into lines before: `\n` never reaches the
            // reader, and a stray `\r` inside a line stays in its field
            // (to be refused as a number, naming it) rather than ending
            // the record and dropping the rest of the line.
            reader: byte.map(|b| {
                let reader = ReaderBuilder::new()
                    .delimiter(b)
                    .terminator(Terminator::Any(b'\n'))
                    .build();
                (b, reader)
            }),
            out: Vec::new(),
            ends: vec![0; 8],
            text: String::new(),
            spans: Vec::new(),
        }
    }

    /// Splits `line` (one line, without its line break); the fields are
    /// then [`Fields::get`], [`Fields::len`] and [`Fields::iter`].
    pub(super) fn split(&mut self, line: &str) -> &Self {
        self.text.clear();
        self.spans.clear();
        match &mut self.reader {
            None => {
                self.text.push_str(line);
                whitespace_spans(line, &mut self.spans);
            }
            Some((delimiter, _)) if !line.contains('"') => {
                self.text.push_str(line);
                let mut start = 0;
                for field in line.split(char::from(*delimiter)) {
                    let end = start + field.len();
                    self.spans.push(trimmed(line, start, end));
                    start = end + 1;
                }
            }
            Some((_, reader)) => {
                reader.reset();
                // Unescaping only removes bytes: the output fits in the line.
                if self.out.len() < line.len() {
                    self.out.resize(line.len(), 0);
                }
                let mut input = line.as_bytes();
                let (mut nout, mut nend) = (0, 0);
                loop {
                    let (res, nin, o, e) =
                        reader.read_record(input, &mut self.out[nout..], &mut self.ends[nend..]);
                    input = &input[nin..];
                    nout += o;
                    nend += e;
                    match res {
                        ReadRecordResult::InputEmpty => {}
                        ReadRecordResult::OutputFull => {
                            let n = self.out.len();
                            self.out.resize(2 * n + 16, 0);
                        }
                        ReadRecordResult::OutputEndsFull => {
                            let n = self.ends.len();
                            self.ends.resize(2 * n + 8, 0);
                        }
                        ReadRecordResult::Record | ReadRecordResult::End => break,
                    }
                }
                // Valid UTF-8: the line is, and only ASCII quotes and
                // delimiters were taken out of it.
                self.text
                    .push_str(std::str::from_utf8(&self.out[..nout]).unwrap_or_default());
                let mut start = 0;
                for &end in &self.ends[..nend] {
                    let end = end.min(self.text.len());
                    self.spans.push(trimmed(&self.text, start, end));
                    start = end;
                }
            }
        }
        while self.spans.last().is_some_and(|&(a, b)| a == b) {
            self.spans.pop();
        }
        self
    }

    /// Number of fields.
    pub(super) fn len(&self) -> usize {
        self.spans.len()
    }

    /// Field `i` (0-based).
    pub(super) fn get(&self, i: usize) -> Option<&str> {
        self.spans.get(i).map(|&(a, b)| &self.text[a..b])
    }

    /// The fields.
    pub(super) fn iter(&self) -> impl Iterator<Item = &str> {
        self.spans.iter().map(|&(a, b)| &self.text[a..b])
    }
}

/// The range of `text[start..end]` after [`strip_quotes`].
fn trimmed(text: &str, start: usize, end: usize) -> (usize, usize) {
    let Some(field) = text.get(start..end) else {
        return (start, start);
    };
    let inner = strip_quotes(field);
    if inner.is_empty() {
        return (start, start);
    }
    // `inner` is a sub-slice of `field`: its offset is a pointer difference.
    let a = start + (inner.as_ptr() as usize - field.as_ptr() as usize);
    (a, a + inner.len())
}

/// Whitespace-separated fields of `line`: a field opening with `"` runs to
/// the closing quote (`""` inside is a quote, kept as written; the quotes
/// are stripped by [`strip_quotes`]).
fn whitespace_spans(line: &str, spans: &mut Vec<(usize, usize)>) {
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b' ' || b[i] == b'\t' || line[i..].starts_with(char::is_whitespace) {
            i += line[i..].chars().next().map_or(1, char::len_utf8);
            continue;
        }
        let start = i;
        if b[i] == b'"' {
            i += 1;
            while i < b.len() {
                if b[i] == b'"' {
                    if b.get(i + 1) == Some(&b'"') {
                        i += 2;
                        continue;
                    }
                    i += 1;
                    break;
                }
                i += 1;
            }
        }
        // To the next whitespace (a closing quote normally meets it).
        while i < b.len() && !line[i..].starts_with(char::is_whitespace) {
            i += line[i..].chars().next().map_or(1, char::len_utf8);
        }
        spans.push(trimmed(line, start, i));
    }
}

/// The fields of one line (owned), for the few lines read once (header,
/// first rows).
pub(super) fn split_fields(line: &str, d: Delimiter) -> Vec<String> {
    Fields::new(d)
        .split(line)
        .iter()
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(line: &str, d: Delimiter) -> Vec<String> {
        split_fields(line, d)
    }

    #[test]
    fn quoted_delimiters_and_quotes() {
        use Delimiter::*;
        assert_eq!(split(r#""x, mm","r, mm""#, Comma), ["x, mm", "r, mm"]);
        assert_eq!(split(r#""x; mm";"r; mm""#, Semicolon), ["x; mm", "r; mm"]);
        assert_eq!(split("\"x\tmm\"\t\"r\tmm\"", Tab), ["x\tmm", "r\tmm"]);
        assert_eq!(
            split(r#""x (mm)"   "r (mm)""#, Whitespace),
            ["x (mm)", "r (mm)"]
        );
        assert_eq!(split(r#""say ""x""",2"#, Comma), [r#"say "x""#, "2"]);
        // Trimmed, trailing empty fields dropped, a quote after a space stripped.
        assert_eq!(split(r#" 1 ; "2" ;;"#, Semicolon), ["1", "2"]);
        assert_eq!(split("  1\t 2  ", Whitespace), ["1", "2"]);
        // A stray carriage return stays in its field.
        assert_eq!(split("1,2\r3,4", Comma), ["1", "2\r3", "4"]);
        // Non-ASCII text survives.
        assert_eq!(split("Höhe [µm];x", Semicolon), ["Höhe [µm]", "x"]);
        // An unclosed quote: the rest of the line is the field.
        assert_eq!(split(r#""1,2"#, Comma), ["1,2"]);
        assert!(split("", Comma).is_empty());
    }

    /// A line without quotes is split at its delimiters, as `csv-core`
    /// splits it: the same line with a quoted empty field appended (which
    /// sends it through `csv-core`, and is dropped as a trailing empty
    /// field) gives the same fields.
    #[test]
    fn lines_without_quotes_split_as_csv_core_splits_them() {
        use Delimiter::*;
        let lines = [
            "0,1",
            " 1,5 ; -0,25 ",
            "x [mm];r [mm];;",
            ";;1",
            "1\t2\t\t3",
            "1,2\r3,4",
            "Höhe [µm],x",
            ",",
            "",
        ];
        for d in [Comma, Semicolon, Tab] {
            let sep = match d {
                Comma => ",",
                Semicolon => ";",
                _ => "\t",
            };
            for l in lines {
                let quoted = format!("{l}{sep}\"\"");
                assert_eq!(split(l, d), split(&quoted, d), "{l:?} {sep:?}");
            }
        }
    }
}
