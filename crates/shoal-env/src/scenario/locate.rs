//! Where things are in a scenario's RON text: the dotted path of every `field:` and the line and
//! column it sits at, so that errors found after parsing (a negative duration, a tank side of
//! zero) can point at the text like parse errors do, and parse errors can name their field.
//!
//! This is a tokenizer, not a parser: it only tracks brackets, strings, comments and
//! `identifier:` pairs, which is all a location needs. Paths leave out variant and struct names
//! (`environment: Tank(side: 0.0)` gives `environment.side`) and list indices.

/// One `field:` in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldSite {
    /// Dotted path of field names from the top level.
    pub path: String,
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based (bytes).
    pub column: usize,
    /// Byte offset of the field name.
    pub offset: usize,
    /// Byte offset just past the field's value (its `,` or the bracket closing its parent).
    pub end: usize,
}

/// A number literal that is not finite (`NaN`, `inf`), which no scenario field accepts.
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    /// The literal as written.
    pub literal: String,
    /// Path of the field it is the value of.
    pub path: String,
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based (bytes).
    pub column: usize,
}

/// What one pass over the text finds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextMap {
    /// Every field, in text order.
    pub fields: Vec<FieldSite>,
    /// Every non-finite number literal, in text order.
    pub non_finite: Vec<NonFinite>,
    line_starts: Vec<usize>,
}

impl TextMap {
    /// Scans `text`.
    pub fn new(text: &str) -> TextMap {
        let bytes = text.as_bytes();
        let mut map = TextMap {
            line_starts: std::iter::once(0)
                .chain(text.match_indices('\n').map(|(i, _)| i + 1))
                .collect(),
            ..TextMap::default()
        };
        // Index (into `map.fields`) of the field whose value is being read, per bracket depth.
        let mut stack: Vec<Option<usize>> = vec![None];
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            match c {
                b'"' => i = skip_string(bytes, i),
                b'/' if bytes.get(i + 1) == Some(&b'/') => {
                    while i < bytes.len() && bytes[i] != b'\n' {
                        i += 1;
                    }
                }
                b'/' if bytes.get(i + 1) == Some(&b'*') => i = skip_block_comment(bytes, i),
                b'(' | b'[' | b'{' => {
                    stack.push(None);
                    i += 1;
                }
                b')' | b']' | b'}' => {
                    if stack.len() > 1 {
                        map.close(stack.pop().flatten(), i);
                    }
                    i += 1;
                }
                b',' => {
                    // A list item or a new field: the previous field's value is over.
                    map.close(stack.last_mut().and_then(Option::take), i);
                    i += 1;
                }
                c if c.is_ascii_alphabetic() || c == b'_' => {
                    let start = i;
                    while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_')
                    {
                        i += 1;
                    }
                    let ident = &text[start..i];
                    let mut j = i;
                    while j < bytes.len() && bytes[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    let is_field = bytes.get(j) == Some(&b':') && bytes.get(j + 1) != Some(&b':');
                    let parent = map.current_path(&stack);
                    if is_field {
                        let top = stack.last_mut().expect("stack never empty");
                        let previous = top.take();
                        map.close(previous, start);
                        let (line, column) = map.line_column(start);
                        let path = if parent.is_empty() {
                            ident.to_string()
                        } else {
                            format!("{parent}.{ident}")
                        };
                        map.fields.push(FieldSite {
                            path,
                            line,
                            column,
                            offset: start,
                            end: bytes.len(),
                        });
                        *stack.last_mut().expect("stack never empty") = Some(map.fields.len() - 1);
                    } else if ident == "NaN" || ident == "inf" {
                        let sign = start > 0 && matches!(bytes[start - 1], b'-' | b'+');
                        let from = if sign { start - 1 } else { start };
                        let (line, column) = map.line_column(from);
                        map.non_finite.push(NonFinite {
                            literal: text[from..i].to_string(),
                            path: parent,
                            line,
                            column,
                        });
                    }
                }
                _ => i += 1,
            }
        }
        map
    }

    fn close(&mut self, field: Option<usize>, at: usize) {
        if let Some(k) = field {
            self.fields[k].end = at;
        }
    }

    /// Path of the innermost field being read at the top of `stack`.
    fn current_path(&self, stack: &[Option<usize>]) -> String {
        stack
            .iter()
            .rev()
            .flatten()
            .next()
            .map_or(String::new(), |&k| self.fields[k].path.clone())
    }

    /// Line and column (1-based) of byte `offset`.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let line = self.line_starts.partition_point(|&s| s <= offset);
        (line, offset - self.line_starts[line - 1] + 1)
    }

    /// Byte offset of 1-based `line` and `column`.
    pub fn offset(&self, line: usize, column: usize) -> usize {
        let start = self
            .line_starts
            .get(line.saturating_sub(1))
            .copied()
            .unwrap_or(0);
        start + column.saturating_sub(1)
    }

    /// Path of the innermost field whose value contains byte `offset`, if any.
    pub fn field_at(&self, offset: usize) -> Option<&str> {
        // Fields nest in text order, so the last one containing `offset` is the innermost.
        self.fields
            .iter()
            .rev()
            .find(|f| f.offset <= offset && offset <= f.end)
            .map(|f| f.path.as_str())
    }

    /// The site of `path`, or of its closest written ancestor (a field left to its default is
    /// located at the structure that omits it).
    pub fn locate(&self, path: &str) -> Option<&FieldSite> {
        let mut p = path;
        loop {
            if let Some(site) = self.fields.iter().find(|f| f.path == p) {
                return Some(site);
            }
            p = &p[..p.rfind('.')?];
        }
    }
}

fn skip_string(bytes: &[u8], mut i: usize) -> usize {
    i += 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    i
}

fn skip_block_comment(bytes: &[u8], mut i: usize) -> usize {
    i += 2;
    while i + 1 < bytes.len() && !(bytes[i] == b'*' && bytes[i + 1] == b'/') {
        i += 1;
    }
    i + 2
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// comment with side: 1\n(\n  environment: Tank(side: 20.0, water: (radius: NaN)),\n  description: \"inf: no\",\n  duration: -inf,\n)\n";

    #[test]
    fn paths_lines_and_columns() {
        let map = TextMap::new(TEXT);
        let paths: Vec<_> = map.fields.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "environment",
                "environment.side",
                "environment.water",
                "environment.water.radius",
                "description",
                "duration"
            ]
        );
        let side = map.locate("environment.side").unwrap();
        assert_eq!((side.line, side.column), (3, 21));
        // An omitted field is located at its closest written ancestor.
        assert_eq!(
            map.locate("environment.groups").unwrap().path,
            "environment"
        );
    }

    #[test]
    fn non_finite_literals_outside_strings_and_comments() {
        let map = TextMap::new(TEXT);
        let found: Vec<_> = map
            .non_finite
            .iter()
            .map(|n| (n.literal.as_str(), n.path.as_str(), n.line, n.column))
            .collect();
        assert_eq!(
            found,
            [
                ("NaN", "environment.water.radius", 3, 49),
                ("-inf", "duration", 5, 13)
            ]
        );
    }

    #[test]
    fn field_at_offset() {
        let map = TextMap::new(TEXT);
        assert_eq!(map.field_at(map.offset(3, 27)), Some("environment.side"));
        // Past the water's closing bracket, still inside the environment's value.
        assert_eq!(map.field_at(map.offset(3, 54)), Some("environment"));
        assert_eq!(map.field_at(map.offset(5, 14)), Some("duration"));
    }
}
