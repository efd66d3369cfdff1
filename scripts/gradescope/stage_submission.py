#!/usr/bin/env python3
"""Stages a student's submission for grading: copies the files of
assignments/student-files.txt, and only those, from the submission into a fresh folder
in the assignments/ layout; a file that is missing (or refused) is the stub.

    stage_submission.py SUBMISSION SOURCE STAGE REPORT [options]

  SUBMISSION  what the student handed in: the assignments/ layout (also inside extra
              folders), a .zip of it, or the files loose by their names
  SOURCE      the grader's tree (its assignments/ holds student-files.txt and the stubs)
  STAGE       the folder to write (emptied first); STAGE.unzipped holds what zips gave
  REPORT      the JSON to write: {"files": {file: how it was found}, "notes": [...]}

It exits 0 whenever it staged (whatever it refused: each refusal is a note naming the
file and what to do), 2 on a bad command line, 1 on an internal error (the traceback on
stderr). scripts/gradescope/run_autograder and scripts/grade-class.sh call it.

A submission is untrusted, so:
  - nothing is followed or opened through a symbolic link, and nothing that is not a
    regular file (a FIFO, a socket, a device) is opened, anywhere on the path from the
    submission to a student file: each component is checked with lstat and opened
    with O_NOFOLLOW (O_NONBLOCK, and fstat must say a regular file); such a file is
    refused by name and graded as the stub;
  - a student file larger than --max-file, or holding NUL bytes (not text), is refused;
  - a zip is read by its central directory, and only entries named like a student file
    are extracted, streamed with a byte count (the sizes its headers claim are not
    trusted); a zip over any cap below is not unpacked at all, with a note; entries
    with absolute or ".." paths, links or special files are refused by name;
  - the walk of the submission stops after --max-scan files and folders (32 deep).

Caps (option, environment variable, default):
  --max-unpacked  CG_STAGE_MAX_UNPACKED  64M     bytes unpacked from one zip, all entries
  --max-entry     CG_STAGE_MAX_ENTRY     16M     bytes of one zip entry
  --max-entries   CG_STAGE_MAX_ENTRIES   10000   entries in one zip
  --max-ratio     CG_STAGE_MAX_RATIO     100     unpacked / compressed size of a zip (and
                                                 of any entry), checked above 1 MiB
  --max-file      CG_STAGE_MAX_FILE      1M      bytes of one student file
  --max-scan      CG_STAGE_MAX_SCAN      20000   files and folders looked at
Sizes take a K, M or G suffix (KiB, MiB, GiB). Options win over the environment.

  --build-only    setup: a SUBMISSION that does not exist means the stubs (no notes on
                  missing files)
"""
import argparse
import errno
import json
import os
import shutil
import stat
import sys
import zipfile

DEFAULTS = {  # name: (environment variable, default, is a size)
    "max_unpacked": ("CG_STAGE_MAX_UNPACKED", "64M", True),
    "max_entry": ("CG_STAGE_MAX_ENTRY", "16M", True),
    "max_entries": ("CG_STAGE_MAX_ENTRIES", "10000", False),
    "max_ratio": ("CG_STAGE_MAX_RATIO", "100", False),
    "max_file": ("CG_STAGE_MAX_FILE", "1M", True),
    "max_scan": ("CG_STAGE_MAX_SCAN", "20000", False),
}
RATIO_FLOOR = 1 << 20  # below 1 MiB unpacked, a high ratio costs nothing
MAX_DEPTH = 32
MAX_ODD_NOTES = 20  # links and special files named one by one; the rest are counted
CHUNK = 1 << 16
SKIPPED_DIRS = ("__MACOSX",)  # macOS's zip metadata: copies of every file's resource fork


def parse_size(text):
    t = str(text).strip().upper()
    for suffix in ("IB", "B"):
        if t.endswith(suffix) and len(t) > len(suffix):
            t = t[:-len(suffix)]
            break
    scale = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30}.get(t[-1:], 1)
    number = t[:-1] if t[-1:] in "KMG" and t else t
    value = int(float(number) * scale)
    if value <= 0:
        raise ValueError(text)
    return value


def size_text(n):
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= scale:
            return f"{n / scale:g} {unit}"
    return f"{n} bytes"


def shown(path):
    """A name from the submission, printable whatever its bytes (notes go to JSON and a
    terminal)."""
    text = path.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return text if len(text) <= 200 else text[:200] + "..."


def kind_of(mode):
    """What a non-regular file is, for the notes."""
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISDIR(mode):
        return "a folder"
    return "a special file"


class Refused(Exception):
    """A path of the submission that is not taken; str() is the note's reason."""


class Stager:
    def __init__(self, submission, src, stage, report, build_only, caps):
        self.submission, self.src, self.stage, self.report = submission, src, stage, report
        self.build_only = build_only
        self.caps = caps
        self.notes, self.files = [], {}
        self._noted = set()
        self.refused_names = set()  # student file or folder names that stood as links or specials
        self.wanted = []
        for line in open(os.path.join(src, "assignments", "student-files.txt"), encoding="utf-8"):
            line = line.strip()
            if line and not line.startswith("#"):
                self.wanted.append(line)
        self.tops = {w.split("/")[0] for w in self.wanted if "/" in w}  # a1_vectors, ..., shaders
        self.basenames = {w.rsplit("/", 1)[-1] for w in self.wanted}
        self.scanned = 0
        self.odd_count = 0

    def note(self, text):
        if text not in self._noted:
            self._noted.add(text)
            self.notes.append(text)

    def refuse(self, rel, reason):
        self.note(f"{shown(rel)}: {reason}")

    # --- Walking the submission, never through a link -------------------------------

    def walk(self, base):
        """(folder, its real subfolders, its regular files, its other entries as
        {name: mode}) for each real folder under base, shallowest first; links and
        special files are listed, never followed."""
        queue = [(base, 0)]
        while queue:
            dirpath, depth = queue.pop(0)
            dirs, files, odd = [], [], {}
            try:
                entries = sorted(os.scandir(dirpath), key=lambda e: e.name)
            except OSError:
                continue
            for entry in entries:
                self.scanned += 1
                if self.scanned > self.caps["max_scan"]:
                    self.note(f"Your submission holds more than {self.caps['max_scan']} files and folders: "
                              "only the first were looked at; submit the source files only.")
                    return
                try:
                    mode = entry.stat(follow_symlinks=False).st_mode
                except OSError:
                    continue
                if stat.S_ISDIR(mode):
                    if not entry.name.startswith(".") and entry.name not in SKIPPED_DIRS:
                        dirs.append(entry.name)
                elif stat.S_ISREG(mode):
                    files.append(entry.name)
                else:
                    odd[entry.name] = mode
            yield dirpath, dirs, files, odd
            if depth < MAX_DEPTH:
                queue.extend((os.path.join(dirpath, d), depth + 1) for d in dirs)

    def survey(self, base):
        """The layout root (the shallowest folder holding one of the assignments/
        layout's folders), the regular files by name, and a note for each link or
        special file that stands where a student file or folder could be."""
        root, by_name = None, {}
        self.scanned = self.odd_count = 0
        for dirpath, dirs, files, odd in self.walk(base):
            if root is None and self.tops & set(dirs):
                root = dirpath
            for f in files:
                by_name.setdefault(f, []).append(os.path.join(dirpath, f))
            for name, mode in odd.items():
                # Every one is named: a link to a folder may hold the whole layout.
                self.refused_names.add(name)
                self.odd_count += 1
                if self.odd_count > MAX_ODD_NOTES:
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), base)
                path = os.path.join(dirpath, name)
                # stat() follows the link but opens nothing: only to word the note.
                folder = name in self.tops or (stat.S_ISLNK(mode) and os.path.isdir(path))
                if folder and name not in self.basenames:
                    self.refuse(rel, f"{kind_of(mode)}, not a folder: ignored; submit the files themselves")
                else:
                    self.refuse(rel, f"{kind_of(mode)}, not a file: ignored; submit the file itself")
        if self.odd_count > MAX_ODD_NOTES:
            self.note(f"... and {self.odd_count - MAX_ODD_NOTES} more links or special files: ignored.")
        return root, by_name

    # --- Reading one file safely ----------------------------------------------------

    def open_beneath(self, base, rel):
        """An fd for base/rel, opened one component at a time without following a link
        or opening anything but folders and, at the end, a regular file. Raises Refused
        naming the component at fault (relative to the submission)."""
        parts = [p for p in rel.split("/") if p not in ("", ".")]
        if not parts or ".." in parts:
            raise Refused(rel, "not a path inside your submission")
        fd = os.open(base, os.O_RDONLY | os.O_DIRECTORY)
        done = []
        try:
            for i, part in enumerate(parts):
                last = i == len(parts) - 1
                done.append(part)
                here = os.path.join(*done)
                try:
                    mode = os.stat(part, dir_fd=fd, follow_symlinks=False).st_mode
                except FileNotFoundError:
                    raise Refused(here, None)
                want_dir = not last
                if want_dir and not stat.S_ISDIR(mode):
                    raise Refused(here, f"{kind_of(mode)}, not a folder: ignored; submit the files themselves")
                if last and not stat.S_ISREG(mode):
                    raise Refused(here, f"{kind_of(mode)}, not a file: ignored; submit the file itself")
                flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | (os.O_DIRECTORY if want_dir else 0)
                try:
                    child = os.open(part, flags, dir_fd=fd)
                except OSError as e:
                    if e.errno in (errno.ELOOP, errno.ENOTDIR, errno.ENXIO):
                        raise Refused(here, "changed while it was read: ignored; submit the file itself")
                    raise
                os.close(fd)
                fd = child
                st = os.fstat(fd)
                if (want_dir and not stat.S_ISDIR(st.st_mode)) or (last and not stat.S_ISREG(st.st_mode)):
                    raise Refused(here, f"{kind_of(st.st_mode)}: ignored; submit the file itself")
            result, fd = fd, -1
            return result
        finally:
            if fd >= 0:
                os.close(fd)

    def read_student_file(self, base, rel, shown_rel):
        """(the bytes of the student file at base/rel, None) or, when it is absent or
        refused, (None, None or the refusal's note)."""
        try:
            fd = self.open_beneath(base, rel)
        except Refused as r:
            path, reason = r.args
            if reason is None:
                return None, None
            where = os.path.join(shown_rel, path) if shown_rel else path
            self.refuse(where, reason)
            return None, reason
        with os.fdopen(fd, "rb") as f:
            data = f.read(self.caps["max_file"] + 1)
        where = os.path.join(shown_rel, rel) if shown_rel else rel
        reason = None
        if len(data) > self.caps["max_file"]:
            reason = f"more than {size_text(self.caps['max_file'])}: ignored; submit the source file only"
        elif b"\0" in data:
            reason = "not text (it holds NUL bytes): ignored; submit the source file itself"
        if reason:
            self.refuse(where, reason)
            return None, reason
        return data, None

    # --- Zips -----------------------------------------------------------------------

    def entry_name(self, info):
        """The entry's path inside the zip as folders and a name, or raises Refused."""
        name = info.filename.replace("\\", "/")
        parts = name.split("/")
        if name.startswith("/") or (parts and parts[0].endswith(":")):
            raise Refused(name, "an absolute path in the zip: not unpacked")
        if ".." in parts:
            raise Refused(name, "a path that climbs out of the zip (..): not unpacked")
        parts = [p for p in parts if p not in ("", ".")]
        if not parts:
            raise Refused(name, "an empty path in the zip: not unpacked")
        kind = (info.external_attr >> 16) & 0o170000
        if kind and not stat.S_ISREG(kind) and not stat.S_ISDIR(kind):
            raise Refused(name, f"{kind_of(kind)} in the zip: not unpacked; zip the files themselves")
        return parts

    def unpack(self, zip_rel, into):
        """Unpacks the student files of the zip at submission/zip_rel into `into`;
        True when something was unpacked."""
        caps = self.caps
        label = shown(zip_rel)
        try:
            fd = self.open_beneath(self.submission, zip_rel)
        except Refused as r:
            if r.args[1] is not None:
                self.refuse(r.args[0], r.args[1])
            return False
        try:
            with os.fdopen(fd, "rb") as raw:
                zipped_size = os.fstat(raw.fileno()).st_size
                with zipfile.ZipFile(raw) as archive:
                    infos = archive.infolist()
                    # The central directory's word first: an honest zip over a cap is
                    # refused before a byte is unpacked.
                    if len(infos) > caps["max_entries"]:
                        self.note(f"{label}: more than {caps['max_entries']} entries: not unpacked; "
                                  "submit the source files only")
                        return False
                    claimed = sum(i.file_size for i in infos)
                    if claimed > caps["max_unpacked"]:
                        self.note(f"{label}: more than {size_text(caps['max_unpacked'])} unpacked: not unpacked; "
                                  "submit the source files only")
                        return False
                    if claimed > RATIO_FLOOR and claimed > caps["max_ratio"] * max(zipped_size, 1):
                        self.note(f"{label}: compressed more than {caps['max_ratio']:g} times (a zip bomb?): "
                                  "not unpacked; submit the source files only")
                        return False
                    for info in infos:
                        if info.file_size > RATIO_FLOOR and info.file_size > caps["max_ratio"] * max(info.compress_size, 1):
                            self.note(f"{label}: {shown(info.filename)} is compressed more than "
                                      f"{caps['max_ratio']:g} times (a zip bomb?): not unpacked; "
                                      "submit the source files only")
                            return False
                    return self.extract(archive, infos, label, into)
        except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, ValueError, NotImplementedError,
                RuntimeError, OSError) as e:
            shutil.rmtree(into, ignore_errors=True)
            self.note(f"{label}: could not unpack it ({shown(str(e))}): zip the source files again")
            return False

    def extract(self, archive, infos, label, into):
        caps = self.caps
        total = 0
        taken = 0
        for info in infos:
            try:
                parts = self.entry_name(info)
            except Refused as r:
                self.note(f"{label}: {shown(r.args[0])}: {r.args[1]}")
                self.refused_names.add(info.filename.replace("\\", "/").rsplit("/", 1)[-1])
                continue
            if info.is_dir() or parts[-1] not in self.basenames:
                continue  # only what could be a student file is unpacked
            if any(p.startswith(".") or p in SKIPPED_DIRS for p in parts[:-1]):
                continue
            dest = os.path.join(into, *parts)
            if os.path.lexists(dest):
                continue  # the same name twice in one zip: the first wins
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            size = 0
            # Counted while streaming: a header may claim 1 KB for a gigabyte.
            with archive.open(info) as src, open(dest, "xb") as out:
                while True:
                    chunk = src.read(CHUNK)
                    if not chunk:
                        break
                    size += len(chunk)
                    total += len(chunk)
                    if size > caps["max_entry"] or total > caps["max_unpacked"]:
                        out.close()
                        shutil.rmtree(into, ignore_errors=True)
                        cap = caps["max_entry"] if size > caps["max_entry"] else caps["max_unpacked"]
                        what = f"{shown(info.filename)} is" if size > caps["max_entry"] else "it is"
                        self.note(f"{label}: {what} more than {size_text(cap)} unpacked: not unpacked; "
                                  "submit the source files only")
                        return False
                    out.write(chunk)
            taken += 1
        return taken > 0

    # --- Staging --------------------------------------------------------------------

    def run(self):
        submission = self.submission
        if not os.path.isdir(submission):
            if self.build_only:
                submission = os.path.join(self.src, "assignments")  # setup: build the stubs
            else:
                self.note(f"The submission folder {shown(submission)} is missing: everything is graded as the stubs.")
                submission = None
        self.submission = submission
        root, by_name = self.survey(submission) if submission else (None, {})
        base = submission
        if submission and root is None:
            # A zip nobody unpacked: unpack it next to the stage, and look again.
            zips = sorted(p for name, paths in by_name.items() if name.lower().endswith(".zip") for p in paths)
            if zips:
                unpacked = self.stage + ".unzipped"
                shutil.rmtree(unpacked, ignore_errors=True)
                os.makedirs(unpacked)
                for z in zips:
                    rel = os.path.relpath(z, submission)
                    if self.unpack(rel, os.path.join(unpacked, os.path.basename(z))):
                        self.note(f"Unpacked {shown(rel)}.")
                # With nothing of use in the zips (a refused one, say), the loose files
                # beside them still count.
                u_root, u_by_name = self.survey(unpacked)
                if u_root is not None or any(n in u_by_name for n in self.basenames):
                    base, root, by_name = unpacked, u_root, u_by_name
        if root is not None and root != base:
            self.note(f"Your files were found in the folder {shown(os.path.relpath(root, base))}/ of your submission.")

        shutil.rmtree(self.stage, ignore_errors=True)
        os.makedirs(self.stage)
        missing = []
        for rel in self.wanted:
            dest = os.path.join(self.stage, rel)
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            data, how, refusal = None, "submitted", None
            if root is not None:
                prefix = os.path.relpath(root, base) if root != base else ""
                data, refusal = self.read_student_file(root, rel, prefix)
            if data is None and refusal is None:
                candidates = by_name.get(os.path.basename(rel), [])
                if len(candidates) == 1:
                    found = os.path.relpath(candidates[0], base)
                    data, refusal = self.read_student_file(base, found, "")
                    if data is not None:
                        how = "found as " + shown(found)
                        self.note(f"{rel}: taken from {shown(found)} (expected at {rel}).")
                elif len(candidates) > 1:
                    self.note(f"{rel}: {len(candidates)} files of that name and none at {rel}; "
                              "graded as the stub. Submit the assignments/ folder's layout.")
            if data is None:
                refused = refusal is not None or bool({os.path.basename(rel), rel.split("/")[0]} & self.refused_names)
                with open(os.path.join(self.src, "assignments", rel), "rb") as f:
                    data = f.read()
                why = refusal.split(": ")[0] if refusal else "see the notes"
                how = "missing: the stub" + (f" (refused: {why})" if refused else "")
                if not refused:
                    missing.append(rel)
            # A fresh file: new timestamps, so the build always compiles what was submitted.
            with open(dest, "wb") as out:
                out.write(data)
            os.chmod(dest, 0o644)
            self.files[rel] = how
        if missing and not self.build_only:
            self.note("Not in your submission (graded as the untouched stubs, so their tests score 0): "
                      + ", ".join(missing) + ".")
        for dirpath, dirnames, _ in os.walk(self.stage):
            for d in dirnames:
                os.chmod(os.path.join(dirpath, d), 0o755)
        os.chmod(self.stage, 0o755)
        tmp = self.report + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump({"files": self.files, "notes": self.notes}, f, indent=2)
        os.replace(tmp, self.report)
        for n in self.notes:
            print("stage_submission: " + n)


def main(argv):
    parser = argparse.ArgumentParser(
        prog="stage_submission.py", formatter_class=argparse.RawDescriptionHelpFormatter,
        description=__doc__.split("\n\n", 1)[0], epilog=__doc__.split("\n\n", 1)[1])
    parser.add_argument("submission")
    parser.add_argument("source")
    parser.add_argument("stage")
    parser.add_argument("report")
    parser.add_argument("--build-only", action="store_true")
    for name, (env, default, _) in DEFAULTS.items():
        parser.add_argument("--" + name.replace("_", "-"), dest=name, metavar="N",
                            help=f"(default {default}, or ${env})")
    args = parser.parse_args(argv)
    caps = {}
    for name, (env, default, is_size) in DEFAULTS.items():
        value = getattr(args, name) or os.environ.get(env) or default
        try:
            caps[name] = parse_size(value) if is_size else (float(value) if name == "max_ratio" else int(value))
            if caps[name] <= 0:
                raise ValueError(value)
        except (ValueError, IndexError):
            parser.error(f"--{name.replace('_', '-')} (or ${env}): {value!r} is not a positive "
                         + ("size (e.g. 64M)" if is_size else "number"))
    Stager(os.path.abspath(args.submission), os.path.abspath(args.source), os.path.abspath(args.stage),
           os.path.abspath(args.report), args.build_only, caps).run()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
