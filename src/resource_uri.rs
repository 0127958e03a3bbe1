//! The `fmuResourceLocation` URI of `fmi2Instantiate` as a path of the platform the
//! library runs on (docs/platforms.md, "Portable code").
//!
//! Unix: `file:///dir`, `file:/dir` and `file://localhost/dir` are `/dir`; the decoded
//! bytes are the path's bytes, whatever their encoding.
//! Windows: `file:///C:/dir` (also `file:/C:/dir`, `file://localhost/C:/dir` and the old
//! `C|`) is `C:\dir`; `file://server/share/dir` is the UNC path `\\server\share\dir`; the
//! decoded bytes must be UTF-8 (RFC 8089), as the path is handed to Windows as text.
//!
//! The conversion is one pure function of the URI and the path style, so both styles are
//! tested on any host.

/// Which path syntax to produce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStyle {
    Unix,
    Windows,
}

impl PathStyle {
    /// The style of the platform this library was compiled for.
    pub const NATIVE: PathStyle = if cfg!(windows) {
        PathStyle::Windows
    } else {
        PathStyle::Unix
    };
}

/// The path of a `file:` URI, as bytes in the given style (UTF-8 for Windows), or why the
/// URI names none.
pub fn file_uri_to_path_bytes(uri: &str, style: PathStyle) -> Result<Vec<u8>, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("resource location {uri:?} is not a file: URI"))?;
    let (host, path) = match rest.strip_prefix("//") {
        Some(authority_path) => {
            let slash = authority_path.find('/').unwrap_or(authority_path.len());
            let (host, path) = authority_path.split_at(slash);
            (if host == "localhost" { "" } else { host }, path)
        }
        None => ("", rest),
    };
    let decoded =
        percent_decode(path).ok_or_else(|| format!("resource location {uri:?}: bad %-escape"))?;
    if decoded.first() != Some(&b'/') {
        return Err(format!("resource location {uri:?} is not an absolute path"));
    }
    match style {
        PathStyle::Unix if host.is_empty() => Ok(decoded),
        PathStyle::Unix => Err(format!("resource location {uri:?} names a remote host")),
        PathStyle::Windows => {
            let text = String::from_utf8(decoded)
                .map_err(|_| format!("resource location {uri:?} is not UTF-8"))?;
            windows_path(&text, host)
                .map(String::into_bytes)
                .ok_or_else(|| {
                    format!(
                        "resource location {uri:?} is not an absolute Windows path \
                         (file:///C:/dir or file://server/share/dir)"
                    )
                })
        }
    }
}

/// `/C:/dir` -> `C:\dir`; with a host, `/share/dir` -> `\\host\share\dir`.
fn windows_path(path: &str, host: &str) -> Option<String> {
    if !host.is_empty() {
        let share = path.trim_start_matches('/');
        return (!share.is_empty()).then(|| format!(r"\\{host}\{}", share.replace('/', r"\")));
    }
    let bytes = path.as_bytes();
    let drive = bytes.len() >= 3
        && bytes[1].is_ascii_alphabetic()
        && (bytes[2] == b':' || bytes[2] == b'|')
        && (bytes.len() == 3 || bytes[3] == b'/');
    if !drive {
        return None;
    }
    let tail = path[3..].replace('/', r"\");
    let tail = if tail.is_empty() {
        r"\".to_owned()
    } else {
        tail
    };
    Some(format!("{}:{tail}", &path[1..2]))
}

/// `%XX` escapes decoded to bytes; `None` for a malformed escape.
fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
                return None;
            }
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    Some(decoded)
}

#[cfg(test)]
mod tests {
    use super::{file_uri_to_path_bytes, PathStyle};

    fn windows(uri: &str) -> Result<String, String> {
        file_uri_to_path_bytes(uri, PathStyle::Windows).map(|b| String::from_utf8(b).unwrap())
    }

    fn unix(uri: &str) -> Result<Vec<u8>, String> {
        file_uri_to_path_bytes(uri, PathStyle::Unix)
    }

    #[test]
    fn windows_drive_letters() {
        assert_eq!(windows("file:///C:/dir/res"), Ok(r"C:\dir\res".to_owned()));
        assert_eq!(windows("file:/D:/a%20b/"), Ok(r"D:\a b\".to_owned()));
        assert_eq!(windows("file://localhost/c:/x"), Ok(r"c:\x".to_owned()));
        assert_eq!(windows("file:///C|/x"), Ok(r"C:\x".to_owned()));
        assert_eq!(windows("file:///C:"), Ok(r"C:\".to_owned()));
        assert_eq!(
            windows("file:///C:/%C3%BCber"),
            Ok("C:\\\u{fc}ber".to_owned())
        );
    }

    #[test]
    fn windows_unc_and_refusals() {
        assert_eq!(
            windows("file://server/share/dir"),
            Ok(r"\\server\share\dir".to_owned())
        );
        for bad in [
            "file:///dir",
            "file:///C",
            "file:///CD:/x",
            "file://server",
            "file:C:/x",
        ] {
            let error = windows(bad).unwrap_err();
            assert!(error.contains("not an absolute"), "{bad}: {error}");
        }
        assert!(windows("file:///C:/%FF").unwrap_err().contains("not UTF-8"));
        assert!(windows("file:///C:/%2")
            .unwrap_err()
            .contains("bad %-escape"));
        assert!(windows("http://x/C:/")
            .unwrap_err()
            .contains("not a file: URI"));
    }

    #[test]
    fn unix_paths_keep_their_bytes() {
        assert_eq!(unix("file:///tmp/a%20b"), Ok(b"/tmp/a b".to_vec()));
        assert_eq!(unix("file:///tmp/%FF"), Ok(b"/tmp/\xff".to_vec()));
        assert!(unix("file://server/x").unwrap_err().contains("remote host"));
        assert!(unix("file:///a%+1").unwrap_err().contains("bad %-escape"));
        assert!(unix("file:relative")
            .unwrap_err()
            .contains("not an absolute"));
    }
}
