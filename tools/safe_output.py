"""The output policy of the project's scripts: the programs' rule (README.md, "Output folders") for what a script
writes.

- A file is created new under a temporary name (O_CREAT | O_EXCL | O_NOFOLLOW, relative to the folder opened once,
  so never through a planted link), every write is checked, then it takes its name. An existing file of that name
  is replaced only when the folder's run record lists it with the content it still holds (a file the project wrote,
  unchanged since: fingerprint()); any other file is never replaced: the write is refused (Refused, exit status 2)
  and the file left as it was.
- In a program's run folder (it carries the run record .vispnmpc-run.json) the name is entered in the record before
  the file is created, so that the program's next run removes it with its own files.
- A folder of a script's own (Folder.claim()) follows the programs' rule: created if needed, locked while in use,
  reused only when it carries the record of the same script and nothing but the files it lists, each unchanged since
  it was written, which are then removed.
- A tree of a script's own (claim_tree() / seal_tree(), e.g. the HTML documentation) is the same with a record of
  relative paths; clean_tree() removes, below a folder, exactly what the records there list and is unchanged.

Command line (for the shell scripts): safe_output.py claim-tree DIR PROGRAM | seal-tree DIR PROGRAM |
clean-tree DIR.
"""
import errno
import fcntl
import io
import json
import os
import stat
import sys

RECORD = ".vispnmpc-run.json"
RECORD_MAX_BYTES = 64 * 1024 * 1024


class Refused(Exception):
    """The output cannot be written without touching something the project did not write (exit status 2)."""


def run_script(main, *args):
    """main(*args)'s exit code; a refused output gives `error: <reason>` on stderr and exit status 2."""
    try:
        return main(*args)
    except Refused as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


def partial_name(name):
    stem, dot, ext = name.rpartition(".")
    return f"{stem}.partial.{ext}" if dot and stem else name + ".partial"


def fingerprint(data):
    """"SIZE:FNV1A64" of the bytes data: what a run record says a file holds (the programs' vpOutputFolder uses the
    same); it detects a file changed since it was written, not a deliberate forgery."""
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return f"{len(data)}:{h:016x}"


def read_open_file(fd, limit=None):
    """The bytes of the open file fd, read to its end (at most limit + 1 of them when limit is given, so that the
    caller sees a file that is too large)."""
    chunks, left = [], None if limit is None else limit + 1
    while left is None or left > 0:
        b = os.read(fd, 1 << 20 if left is None else min(left, 1 << 20))
        if not b:
            break
        chunks.append(b)
        if left is not None:
            left -= len(b)
    return b"".join(chunks)


def _file_fingerprint(dfd, name):
    """The fingerprint of the regular file name in dfd (never through a link, never waiting on a FIFO); None if it
    cannot be read."""
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=dfd)
    except OSError:
        return None
    try:
        return fingerprint(read_open_file(fd)) if stat.S_ISREG(os.fstat(fd).st_mode) else None
    finally:
        os.close(fd)


def _plain(name):
    return bool(name) and name not in (".", "..") and "/" not in name and "\0" not in name


def _kind(dfd, name):
    """"" for a regular file, else what the entry is."""
    mode = os.stat(name, dir_fd=dfd, follow_symlinks=False).st_mode
    if stat.S_ISREG(mode):
        return ""
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a folder"
    return "a special file"


def _exists(dfd, name):
    try:
        os.stat(name, dir_fd=dfd, follow_symlinks=False)
        return True
    except FileNotFoundError:
        return False


def _read_record(dfd, where):
    """The record of the folder dfd ({"program": str, "files": [str], "content": {name: fingerprint}}), None without
    one."""
    if not _exists(dfd, RECORD):
        return None
    if _kind(dfd, RECORD):
        raise Refused(f'{where}: its run record {RECORD} is {_kind(dfd, RECORD)}')
    fd = os.open(RECORD, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=dfd)
    try:
        text = read_open_file(fd, RECORD_MAX_BYTES)
        if len(text) > RECORD_MAX_BYTES:
            raise Refused(f"{where}: its run record {RECORD} is too large")
    finally:
        os.close(fd)
    try:
        rec = json.loads(text)
        ok = isinstance(rec, dict) and isinstance(rec.get("program"), str) and isinstance(rec.get("files"), list)
        ok = ok and all(isinstance(n, str) for n in rec["files"])
        rec.setdefault("content", {})
        ok = ok and isinstance(rec["content"], dict) and all(isinstance(v, str) for v in rec["content"].values())
    except ValueError:
        ok = False
    if not ok:
        raise Refused(f"{where}: its run record {RECORD} is not valid")
    return rec


def _write_new(dfd, name, data, where):
    """Creates name new in dfd (O_EXCL | O_NOFOLLOW) with data, every write checked; removed again on a failure."""
    try:
        fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666, dir_fd=dfd)
    except FileExistsError:
        raise Refused(f"{where}/{name} exists (a leftover or not written by this project): not replaced") from None
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
    except BaseException:
        os.close(fd)
        os.unlink(name, dir_fd=dfd)
        raise
    os.close(fd)


def _write_record(dfd, rec, where):
    tmp = partial_name(RECORD)
    if _exists(dfd, tmp):
        if _kind(dfd, tmp):  # only a leftover of the project's own record write may go
            raise Refused(f"{where}: {tmp} is {_kind(dfd, tmp)}, not a file the project wrote")
        os.unlink(tmp, dir_fd=dfd)
    _write_new(dfd, tmp, (json.dumps(rec, indent=1) + "\n").encode(), where)
    os.replace(tmp, RECORD, src_dir_fd=dfd, dst_dir_fd=dfd)


def _try_lock(dfd):
    """True when the folder dfd is now locked by this process; False while another run holds it."""
    try:
        fcntl.flock(dfd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except OSError as e:
        if e.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return False
        raise


def _in_use(where):
    return Refused(f'{where} is in use by another run (it is locked): wait for it or choose another folder')


def _lock(dfd, where):
    if not _try_lock(dfd):
        raise _in_use(where)


def _scratch(rec, name):
    """The marker of an unfinished run or a temporary file of a listed name: no content to check."""
    return name in ("INCOMPLETE", partial_name("INCOMPLETE")) or any(
        n != name and partial_name(n) == name for n in rec["files"])


def _unchanged(dfd, rec, name):
    return rec["content"].get(name) is not None and _file_fingerprint(dfd, name) == rec["content"][name]


def _check_previous_run(dfd, rec, names, where, program):
    """Refuses unless the folder dfd, holding names (besides its record), is a previous run of \\e program: its
    record names the program and lists every name, each unchanged since it was written (or a temporary file)."""
    if rec is None:
        raise Refused(f'{where} is not empty and holds "{names[0]}", which no run of {program} recorded: '
                      f"choose an empty or new folder, or the folder of a previous run of {program}")
    if rec["program"] != program:
        raise Refused(f'{where} holds a run of {rec["program"]}, not of {program}: choose an empty or new folder')
    listed = set(rec["files"])
    for n in names:
        if n not in listed:
            raise Refused(f'{where} holds "{n}", which the previous run of {program} did not write: '
                          "move it away or choose another folder")
        if _kind(dfd, n):
            raise Refused(f'{where}: "{n}" is {_kind(dfd, n)}, not a file {program} wrote')
        if not _scratch(rec, n) and not _unchanged(dfd, rec, n):
            raise Refused(_changed_text(rec, n, where, program) + ": move it away or choose another folder")


def _changed_text(rec, name, where, writer):
    """Why the file name of a folder with the record rec may not be removed or replaced."""
    if rec["content"].get(name) is None:
        return (f'{where}: the run record of {writer} does not say what "{name}" held, so it may not be the file '
                f"{writer} wrote")
    return f'{where} holds "{name}", changed since {writer} wrote it'


class Folder:
    """An output folder opened once (a link given as the folder is resolved once; links inside are never followed)."""

    def __init__(self, path, create=False):
        self.path = path
        try:
            if create:
                os.makedirs(path, exist_ok=True)
            self.fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
        except (NotADirectoryError, FileExistsError):
            raise Refused(f'output folder "{path}" exists and is not a folder') from None
        except OSError as e:
            raise Refused(f'output folder "{path}": {e.strerror}') from None
        self.locked = False
        self.record = _read_record(self.fd, f'output folder "{path}"')

    @classmethod
    def existing(cls, path):
        """A folder someone else owns: a program's run folder (with its record) or any other folder."""
        return cls(path)

    @classmethod
    def claim(cls, path, program):
        """A folder of the script \\e program's own, under the programs' rule (see the module's description)."""
        f = cls(path, create=True)
        where = f'output folder "{path}"'
        _lock(f.fd, where)
        f.locked = True
        names = sorted(n for n in os.listdir(f.fd) if n not in (RECORD, partial_name(RECORD)))
        if names:
            _check_previous_run(f.fd, f.record, names, where, program)
            for n in names:
                os.unlink(n, dir_fd=f.fd)
        f.record = {"program": program, "files": [], "content": {}}
        _write_record(f.fd, f.record, where)
        return f

    def listed(self, name):
        return self.record is not None and name in self.record["files"]

    def enter(self, name):
        """Enters name (and its temporary name) in the folder's record, when it has one."""
        if self.record is None or (self.listed(name) and self.listed(partial_name(name))):
            return
        self._own(required=True)  # a program's run folder: no run of it may be writing it meanwhile
        for n in (name, partial_name(name)):
            if n not in self.record["files"]:
                self.record["files"].append(n)
        _write_record(self.fd, self.record, f'output folder "{self.path}"')

    def write(self, name, data):
        """Writes the file name with the bytes data (see the module's description)."""
        if not _plain(name) or name in (RECORD, partial_name(RECORD)):
            raise Refused(f'"{name}" is not a valid output file name')
        where = f"{self.path}"
        replaceable = self.listed(name)
        if _exists(self.fd, name):
            if not replaceable:
                raise Refused(f"{where}/{name} exists and was not written by this project: not replaced "
                              "(move it away or choose another output)")
            if _kind(self.fd, name):
                raise Refused(f"{where}/{name} is {_kind(self.fd, name)}: not replaced")
            if not _unchanged(self.fd, self.record, name):
                raise Refused(_changed_text(self.record, name, f'output folder "{where}"', self.record["program"]) +
                              ": not replaced (move it away or choose another output)")
        self.enter(name)
        tmp = partial_name(name)
        if self.listed(tmp) and _exists(self.fd, tmp) and not _kind(self.fd, tmp):
            os.unlink(tmp, dir_fd=self.fd)  # a leftover of an interrupted write of the project's
        _write_new(self.fd, tmp, data, where)
        self._record_content(name, fingerprint(data))
        if replaceable:
            os.replace(tmp, name, src_dir_fd=self.fd, dst_dir_fd=self.fd)
            return
        try:  # never over a file that appeared meanwhile: link(2) does not replace
            os.link(tmp, name, src_dir_fd=self.fd, dst_dir_fd=self.fd, follow_symlinks=False)
        except FileExistsError:
            os.unlink(tmp, dir_fd=self.fd)
            raise Refused(f"{where}/{name} exists and was not written by this project: not replaced") from None
        os.unlink(tmp, dir_fd=self.fd)

    def _own(self, required):
        """Locks the folder before its record changes (and reads the record again, as it is now); False (or Refused
        when \\e required) while another run holds it."""
        if self.locked:
            return True
        if not _try_lock(self.fd):
            if required:
                raise _in_use(f'output folder "{self.path}"')
            return False
        self.locked = True
        self.record = _read_record(self.fd, f'output folder "{self.path}"')
        return True

    def _record_content(self, name, fp):
        """Records what name holds, before it takes its name. Skipped while the program that owns the folder runs
        (it holds the lock and fingerprints the files it expects when it finishes)."""
        if self.record is None or not self._own(required=False):
            return
        self.record["content"][name] = fp
        _write_record(self.fd, self.record, f'output folder "{self.path}"')

    def close(self):
        os.close(self.fd)


def write_file(path, data):
    """Writes the file path (its folder is someone else's: a program's run folder or any other folder)."""
    folder = Folder.existing(os.path.dirname(path) or ".")
    try:
        folder.write(os.path.basename(path), data)
    finally:
        folder.close()


def replace_project_file(path, data):
    """A file of the project's own tree that a script regenerates (a documentation page, its figures): written new
    under its temporary name beside it, then renamed over it (a link of that name is replaced, never followed)."""
    folder = Folder.existing(os.path.dirname(path) or ".")
    name = os.path.basename(path)
    try:
        tmp = partial_name(name)
        _write_new(folder.fd, tmp, data, folder.path)
        os.replace(tmp, name, src_dir_fd=folder.fd, dst_dir_fd=folder.fd)
    finally:
        folder.close()


def figure_bytes(fig, **kwargs):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", **kwargs)
    return buf.getvalue()


def save_figure(fig, out_dir, name, **kwargs):
    """Writes the figure as out_dir/name (PNG) under the policy above."""
    write_file(os.path.join(out_dir, name), figure_bytes(fig, **kwargs))


def _walk(root):
    """Relative paths of the regular files below root, and of its folders (deepest first); anything else refused."""
    files, dirs = [], []
    for top, subdirs, names in os.walk(root, topdown=False, followlinks=False):
        rel = os.path.relpath(top, root)
        for n in subdirs + names:
            p = os.path.join(top, n)
            mode = os.lstat(p).st_mode
            r = n if rel == "." else os.path.join(rel, n)
            if stat.S_ISDIR(mode):
                dirs.append(r)
            elif stat.S_ISREG(mode):
                files.append(r)
            else:
                raise Refused(f'"{p}" is {"a symbolic link" if stat.S_ISLNK(mode) else "a special file"}, '
                              "not a file the project wrote")
    return files, dirs


def claim_tree(root, program):
    """A tree of \\e program's own: created if needed; an existing one must carry its record, which lists every file
    in it (relative paths); those are removed, then its emptied folders."""
    os.makedirs(root, exist_ok=True)
    if os.path.islink(root):
        root = os.path.realpath(root)
    fd = os.open(root, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    try:
        rec = _read_record(fd, f'output folder "{root}"')
        files, dirs = _walk(root)
        files = [f for f in files if f not in (RECORD, partial_name(RECORD))]
        if files or dirs:
            _check_previous_run(fd, rec, files if rec else files or dirs, f'output folder "{root}"', program)
            for f in files:
                os.unlink(os.path.join(root, f))
            for d in dirs:  # deepest first
                os.rmdir(os.path.join(root, d))
        _write_record(fd, {"program": program, "files": [], "content": {}}, f'output folder "{root}"')
    finally:
        os.close(fd)


def seal_tree(root, program):
    """Records every file below root as written by \\e program (after it wrote them into a claimed tree)."""
    fd = os.open(root, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    try:
        rec = _read_record(fd, f'output folder "{root}"')
        if rec is None or rec["program"] != program:
            raise Refused(f'output folder "{root}" was not claimed by {program}')
        files, _ = _walk(root)
        rec["files"] = sorted(f for f in files if f not in (RECORD, partial_name(RECORD)))
        rec["content"] = {f: _file_fingerprint(fd, f) for f in rec["files"]}
        _write_record(fd, rec, f'output folder "{root}"')
    finally:
        os.close(fd)


def clean_tree(root):
    """Below root, removes exactly what the run records list, then the folders that this leaves empty; returns the
    paths left in place (what the project did not write)."""
    root = os.path.normpath(root)
    if not os.path.lexists(root) or os.path.islink(root):
        return [root] if os.path.lexists(root) else []
    emptied = set()
    for top, _, names in os.walk(root, followlinks=False):
        if RECORD not in names or os.path.islink(os.path.join(top, RECORD)):
            continue
        fd = os.open(top, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
        try:
            rec = _read_record(fd, f'folder "{top}"')
            left = False
            for f in rec["files"]:
                p = os.path.normpath(os.path.join(top, f))
                if not p.startswith(top + os.sep) or not os.path.isfile(p) or os.path.islink(p):
                    continue
                if _scratch(rec, f) or _file_fingerprint(fd, f) == rec["content"].get(f):
                    os.unlink(p)
                    emptied.add(os.path.dirname(p))
                else:
                    left = True  # changed since it was written: the user's now
            if not left:
                for n in (RECORD, partial_name(RECORD)):
                    if _exists(fd, n):
                        os.unlink(n, dir_fd=fd)
                        emptied.add(top)
        finally:
            os.close(fd)
    for top, subdirs, names in os.walk(root, topdown=False, followlinks=False):
        for d in subdirs:
            p = os.path.join(top, d)
            if p in emptied and not os.path.islink(p) and not os.listdir(p):
                os.rmdir(p)
                emptied.add(top)
    if root in emptied and not os.listdir(root):
        os.rmdir(root)
        return []
    kept = []
    for top, subdirs, names in os.walk(root, followlinks=False):
        kept += [os.path.join(top, n) for n in names]
        kept += [os.path.join(top, d) for d in subdirs if os.path.islink(os.path.join(top, d))]
    return kept


def main(argv):
    usage = "usage: safe_output.py claim-tree DIR PROGRAM | seal-tree DIR PROGRAM | clean-tree DIR"
    try:
        if len(argv) == 3 and argv[0] == "claim-tree":
            claim_tree(argv[1], argv[2])
        elif len(argv) == 3 and argv[0] == "seal-tree":
            seal_tree(argv[1], argv[2])
        elif len(argv) == 2 and argv[0] == "clean-tree":
            for p in clean_tree(argv[1]):
                print(f"kept (not written by the project): {p}")
        else:
            print(usage, file=sys.stderr)
            return 2
    except (Refused, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
