//! CSV tables and JSON documents, and the all-or-nothing writing of a set of output files.

use std::io;
use std::path::{Path, PathBuf};

/// A CSV table: a header and rows of numbers, written with full precision (shortest text that
/// reads back as the same `f64`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names (with units, e.g. `lift_mm`).
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// A table with these column names and no rows.
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing to a Vec cannot fail; a failure would be a bug in csv.
        let _ = w.write_record(&self.header);
        let bytes = w.into_inner().unwrap_or_default();
        let mut out = String::from_utf8(bytes).unwrap_or_default();
        // The rows straight into one buffer (numbers never need quoting): the same text as
        // the csv writer's from `to_string`, without a `String` per value.
        out.reserve(self.rows.len() * self.header.len() * 20);
        for r in &self.rows {
            crate::number::push_record(&mut out, r);
        }
        out
    }
}

/// A JSON document from any serialisable value (pretty-printed).
///
/// # Errors
///
/// A value that cannot be represented in JSON (e.g. a map with non-string keys).
pub fn to_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(value)
}

/// How a value that is not a number reads in a table or JSON: ±∞ as `unbounded` /
/// `-unbounded`, NaN as `undefined` (a contact stress at a cusp of an undercut contour is
/// infinite; printed as `inf` it would read as a figure).
pub(crate) fn not_a_number(v: f64) -> &'static str {
    if v.is_nan() {
        "undefined"
    } else if v > 0.0 {
        "unbounded"
    } else {
        "-unbounded"
    }
}

/// A set of output files, written all together or not at all.
///
/// The guarantee of [`Outputs::commit`]: when it returns `Ok`, every file of the set holds its
/// new contents; when it returns `Err`, the file system is as it was before the call — no file
/// of the set was created, every file that existed before holds its old contents (and mode),
/// and the directories the commit created are removed again. A process killed in the middle
/// (power loss, `SIGKILL`) can leave `.hvvt-*` staging or backup files beside the targets, but
/// never a target holding partial contents: every target is replaced by one `rename`.
#[derive(Debug, Default)]
pub struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
    /// The files the run read: none of them may be a target (see [`Outputs::reads`]).
    inputs: Vec<PathBuf>,
}

/// Whether `a` and `b` name one existing file (the same inode, so a hard link or a path
/// through a symbolic link counts).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        #[cfg(unix)]
        (Ok(x), Ok(y)) => {
            use std::os::unix::fs::MetadataExt;
            x.dev() == y.dev() && x.ino() == y.ino()
        }
        #[cfg(not(unix))]
        (Ok(_), Ok(_)) => std::fs::canonicalize(a).ok() == std::fs::canonicalize(b).ok(),
        _ => false,
    }
}

/// A file staged beside its target: its temporary path, and the backup of the file it
/// replaces once it is moved in.
struct Staged {
    target: PathBuf,
    temp: PathBuf,
    backup: Option<PathBuf>,
    installed: bool,
}

/// A fresh name `.hvvt-<what>-<pid>-<n>-<name>` beside `target`.
fn sibling(target: &Path, what: &str, n: usize) -> PathBuf {
    let name = target
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    target.with_file_name(format!(
        ".hvvt-{what}-{}-{n}-{nanos:x}-{name}",
        std::process::id()
    ))
}

/// Creates `path` (which must not exist) with `data`. The file is created as any other with
/// `open(O_CREAT)`, so it gets the mode the umask gives (0644 under 022), not tempfile's 0600.
fn write_new(path: &Path, data: &[u8]) -> io::Result<()> {
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    f.write_all(data)?;
    f.sync_all()
}

impl Outputs {
    /// An empty set.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Adds a file.
    pub fn add(&mut self, path: impl Into<PathBuf>, contents: impl Into<Vec<u8>>) {
        self.files.push((path.into(), contents.into()));
    }

    /// Declares a file the run read: committing a set with that file among its targets is
    /// refused before anything is written (`loads X/loads.json -o X` replaced its own input).
    pub fn reads(&mut self, path: impl Into<PathBuf>) {
        self.inputs.push(path.into());
    }

    /// The paths in the set.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|(p, _)| p.as_path())
    }

    /// The number of files in the set.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Writes every file, all or none (the guarantee is [`Outputs`]'s).
    ///
    /// 1. *Stage*: the missing directories are created (and remembered), and every file is
    ///    written, synced, into a new file beside its target (same directory, so the move in is
    ///    a `rename` on one file system).
    /// 2. *Move in*: for each target that exists, a hard link (a copy where links are not
    ///    supported) keeps its old contents as a backup; then the staged file is renamed over
    ///    the target, which replaces it atomically.
    /// 3. On any failure in 1 or 2: every target moved in so far is restored from its backup
    ///    (or removed when it did not exist), the staged files and the created directories are
    ///    removed. On success the backups are removed.
    ///
    /// Two files of the set with the same path, a target that is not a regular file, and a
    /// target that is one of the run's inputs ([`Outputs::reads`]) are refused before anything
    /// is written.
    ///
    /// # Errors
    ///
    /// The I/O error with the path it concerns; nothing was changed then.
    pub fn commit(self) -> Result<Vec<PathBuf>, (PathBuf, io::Error)> {
        let mut seen = std::collections::HashSet::new();
        for (p, _) in &self.files {
            if !seen.insert(p.clone()) {
                return Err((
                    p.clone(),
                    io::Error::new(
                        io::ErrorKind::AlreadyExists,
                        "two outputs of this run have this same name",
                    ),
                ));
            }
        }
        // A device, pipe or socket where a file goes is refused before anything is written: the
        // move in would replace it by a regular file (as root, `-o /dev/null` replaced the
        // device node and every later `> /dev/null` wrote into that file), and the backup copy
        // of a device such as /dev/zero would never end.
        for (p, _) in &self.files {
            if let Ok(m) = std::fs::symlink_metadata(p) {
                let t = m.file_type();
                if !(t.is_file() || t.is_dir() || t.is_symlink()) {
                    return Err((
                        p.clone(),
                        io::Error::new(
                            io::ErrorKind::InvalidInput,
                            "not a regular file (a device, pipe or socket): outputs are written \
                             as regular files, all or nothing; give a file or directory path",
                        ),
                    ));
                }
            }
        }
        for (p, _) in &self.files {
            if let Some(input) = self.inputs.iter().find(|i| same_file(p, i)) {
                return Err((
                    p.clone(),
                    io::Error::new(
                        io::ErrorKind::InvalidInput,
                        format!(
                            "is this run's input {}: writing the outputs here would replace \
                             it; give an output directory or file that holds none of the inputs",
                            input.display()
                        ),
                    ),
                ));
            }
        }
        let mut created_dirs: Vec<PathBuf> = Vec::new();
        let mut staged: Vec<Staged> = Vec::with_capacity(self.files.len());
        let result = Self::stage(&self.files, &mut created_dirs, &mut staged)
            .and_then(|()| Self::move_in(&mut staged));
        match result {
            Ok(()) => {
                for s in &staged {
                    if let Some(b) = &s.backup {
                        let _ = std::fs::remove_file(b);
                    }
                }
                Ok(staged.into_iter().map(|s| s.target).collect())
            }
            Err(e) => {
                Self::roll_back(&staged, &created_dirs);
                Err(e)
            }
        }
    }

    fn stage(
        files: &[(PathBuf, Vec<u8>)],
        created_dirs: &mut Vec<PathBuf>,
        staged: &mut Vec<Staged>,
    ) -> Result<(), (PathBuf, io::Error)> {
        for (n, (path, data)) in files.iter().enumerate() {
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            // Create the missing ancestors one by one, outermost first, remembering each.
            let missing: Vec<&Path> = dir.ancestors().take_while(|a| !a.exists()).collect();
            for d in missing.into_iter().rev() {
                if d.as_os_str().is_empty() {
                    continue;
                }
                std::fs::create_dir(d).map_err(|e| (d.to_path_buf(), e))?;
                created_dirs.push(d.to_path_buf());
            }
            let target = if path.parent().is_some_and(|d| !d.as_os_str().is_empty()) {
                path.clone()
            } else {
                Path::new(".").join(path)
            };
            let mut attempt = 0;
            let temp = loop {
                let t = sibling(&target, "new", n * 16 + attempt);
                match write_new(&t, data) {
                    Ok(()) => break t,
                    Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 15 => {
                        attempt += 1;
                    }
                    Err(e) => {
                        let _ = std::fs::remove_file(&t);
                        return Err((path.clone(), e));
                    }
                }
            };
            staged.push(Staged {
                target: path.clone(),
                temp,
                backup: None,
                installed: false,
            });
        }
        Ok(())
    }

    fn move_in(staged: &mut [Staged]) -> Result<(), (PathBuf, io::Error)> {
        for (n, s) in staged.iter_mut().enumerate() {
            let target = s.target.clone();
            let meta = std::fs::symlink_metadata(&target);
            if let Ok(m) = &meta {
                if m.is_dir() {
                    return Err((
                        target,
                        io::Error::new(
                            io::ErrorKind::AlreadyExists,
                            "a directory stands where this file goes",
                        ),
                    ));
                }
                let b = sibling(&target, "old", n);
                if std::fs::hard_link(&target, &b).is_err() {
                    std::fs::copy(&target, &b).map_err(|e| (target.clone(), e))?;
                }
                s.backup = Some(b);
            }
            std::fs::rename(&s.temp, &target).map_err(|e| (target.clone(), e))?;
            s.installed = true;
        }
        Ok(())
    }

    /// Undoes a failed commit: targets restored (or removed), staged files and created
    /// directories removed. Best effort: each step is tried whatever the others gave.
    fn roll_back(staged: &[Staged], created_dirs: &[PathBuf]) {
        for s in staged.iter().rev() {
            if s.installed {
                match &s.backup {
                    Some(b) => {
                        let _ = std::fs::rename(b, &s.target);
                    }
                    None => {
                        let _ = std::fs::remove_file(&s.target);
                    }
                }
            } else {
                let _ = std::fs::remove_file(&s.temp);
                if let Some(b) = &s.backup {
                    let _ = std::fs::remove_file(b);
                }
            }
        }
        for d in created_dirs.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_numbers_exactly() {
        let mut t = Table::new(&["a", "b"]);
        t.push(vec![0.1 + 0.2, -1.0 / 3.0]);
        let s = t.to_csv();
        let mut r = csv::Reader::from_reader(s.as_bytes());
        let row = r.records().next().unwrap().unwrap();
        assert_eq!(row[0].parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(row[1].parse::<f64>().unwrap(), -1.0 / 3.0);
    }

    #[test]
    fn outputs_are_all_or_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let mut o = Outputs::new();
        o.add(dir.path().join("a.csv"), "x\n");
        // A path whose parent is a file cannot be created: nothing may be written.
        std::fs::write(dir.path().join("blocker"), "").unwrap();
        o.add(dir.path().join("blocker").join("b.csv"), "y\n");
        assert!(o.commit().is_err());
        assert!(!dir.path().join("a.csv").exists());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[cfg(unix)]
    #[test]
    fn a_socket_pipe_or_device_where_a_file_goes_is_refused_and_kept() {
        // A Unix socket stands in for /dev/null or a FIFO (made with std alone, and harmless
        // if the refusal regressed): the set is refused, the socket stays a socket, the other
        // file of the set is not written and nothing is staged.
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let sock = dir.path().join("out.html");
        let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
        let mut o = Outputs::new();
        o.add(dir.path().join("a.csv"), "x\n");
        o.add(&sock, "<html>");
        let (path, e) = o.commit().unwrap_err();
        assert_eq!(path, sock);
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput, "{e}");
        assert!(e.to_string().contains("not a regular file"), "{e}");
        assert!(std::fs::symlink_metadata(&sock)
            .unwrap()
            .file_type()
            .is_socket());
        assert_eq!(listing(dir.path()), ["out.html"]);
    }

    #[test]
    fn an_input_among_the_targets_is_refused_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("loads.json");
        std::fs::write(&input, "the input\n").unwrap();
        // Reached through another path (a symbolic link to the directory): still one file.
        let link = dir.path().join("via");
        std::os::unix::fs::symlink(dir.path(), &link).unwrap();
        let mut o = Outputs::new();
        o.reads(&input);
        o.add(dir.path().join("a.csv"), "x\n");
        o.add(link.join("loads.json"), "{}");
        let (path, e) = o.commit().unwrap_err();
        assert_eq!(path, link.join("loads.json"));
        assert!(e.to_string().contains("is this run's input"), "{e}");
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "the input\n");
        assert_eq!(listing(dir.path()), ["loads.json", "via"]);
        // An input that is not a target does not stop the set.
        let mut o = Outputs::new();
        o.reads(&input);
        o.add(dir.path().join("b.csv"), "y\n");
        assert!(o.commit().is_ok());
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_move_in_restores_every_file_that_existed() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        std::fs::write(&a, "old a\n").unwrap();
        // The last file of the set fails when it is moved in: a directory stands there.
        std::fs::create_dir(dir.path().join("c.csv")).unwrap();
        let mut o = Outputs::new();
        o.add(&a, "new a\n");
        o.add(dir.path().join("b.csv"), "new b\n");
        o.add(dir.path().join("sub").join("d.csv"), "new d\n");
        o.add(dir.path().join("c.csv"), "new c\n");
        let (p, _) = o.commit().unwrap_err();
        assert!(p.ends_with("c.csv"));
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "old a\n");
        assert_eq!(listing(dir.path()), ["a.csv", "c.csv"]);
        assert!(listing(&dir.path().join("c.csv")).is_empty());
    }

    #[test]
    fn a_successful_commit_replaces_and_leaves_no_staging_files() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        std::fs::write(&a, "old a\n").unwrap();
        let mut o = Outputs::new();
        o.add(&a, "new a\n");
        o.add(dir.path().join("b.csv"), "new b\n");
        assert_eq!(o.commit().unwrap().len(), 2);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "new a\n");
        assert_eq!(listing(dir.path()), ["a.csv", "b.csv"]);
    }

    #[test]
    fn two_files_of_one_name_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let mut o = Outputs::new();
        o.add(dir.path().join("a.csv"), "1");
        o.add(dir.path().join("a.csv"), "2");
        assert!(o.commit().is_err());
        assert!(listing(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn files_get_the_mode_the_umask_gives() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        // A file created the ordinary way shows what the umask gives (0644 under 022).
        let plain = dir.path().join("plain");
        std::fs::write(&plain, "").unwrap();
        let want = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
        let mut o = Outputs::new();
        o.add(dir.path().join("a.dxf"), "x");
        o.commit().unwrap();
        let got = std::fs::metadata(dir.path().join("a.dxf"))
            .unwrap()
            .permissions()
            .mode()
            & 0o777;
        assert_eq!(got, want, "{got:o} against {want:o}");
        assert_ne!(got, 0o600);
    }
}
