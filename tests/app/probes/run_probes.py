#!/usr/bin/env python3
"""Hostile-input probes of mmrl, one row each in probes.py (PROBES, built on FIXTURES).

Usage: run_probes.py MMRL SOURCE_DIR WORK_DIR [--only ID...]

Every probe runs in a fresh folder WORK_DIR/<id>; fixtures (finished stores, shards...) are built
once per suite run in WORK_DIR/fixtures/<name> and copied in. A probe's command is an argument
vector (never a shell). It passes when: the exit code is the row's `exit`; the row's `says`
fragment(s) appear in stderr (or stdout, `stream: "stdout"`); stderr holds no raw ESC and no number
of 40+ digits; it ends within `timeout` seconds (default 20); every path in `unchanged` has the same
sha256 (a folder: the same names and bytes) after as before; no path (or glob) in `absent` exists
after; each file of `file_contains` holds its fragment and each of `file_lacks` does not. Rows whose
`requires` this machine lacks ("mpirun": on PATH, and the binary built with MPI unless
MMRL_PROBES_MPI=0 says not; "non-root") are reported as SKIP. Exit code 1 if any fails.
"""
import argparse, glob, hashlib, os, re, shutil, sqlite3, stat, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import probes as table  # noqa: E402  (the table: probes.py beside this file)

DEFAULT_TIMEOUT = 20
FIELDS = {"id", "what", "issue", "status", "requires", "setup", "argv", "env", "exit", "says",
          "stream", "timeout", "unchanged", "absent", "file_contains", "file_lacks"}
PLACEHOLDER = re.compile(r"\{(\w+)(?::([\w-]+))?\}")


class SetupError(Exception):
    pass


def expand(value, ctx):
    """{mmrl} {src} {smoke} {here} (the probe's folder) {fixture:NAME} (its folder) in a string."""
    if isinstance(value, bytes):
        return value
    def one(m):
        name, arg = m.group(1), m.group(2)
        if name == "fixture" and arg in table.FIXTURES:
            return os.path.join(ctx["work"], "fixtures", arg)
        if arg is None and name in ctx:
            return ctx[name]
        raise SetupError(f"unknown placeholder {m.group(0)}")
    return PLACEHOLDER.sub(one, value)


def needed_fixtures(setup):
    """The fixtures a setup copies from ("NAME/path") or names in its commands ({fixture:NAME})."""
    names = [src.split("/", 1)[0] for src in setup.get("copy", {}).values()]
    for step in setup.get("run", []):
        argv = step["argv"] if isinstance(step, dict) else step
        names += [m.group(2) for a in argv if isinstance(a, str)
                  for m in PLACEHOLDER.finditer(a) if m.group(1) == "fixture"]
    return names


def copy_in(src, dest):
    if os.path.isdir(src):
        shutil.copytree(src, dest, symlinks=True)
        return
    os.makedirs(os.path.dirname(dest) or ".", exist_ok=True)
    shutil.copy2(src, dest)
    for side in ("-wal", "-shm"):  # a store's uncheckpointed pages travel with it
        if os.path.exists(src + side):
            shutil.copy2(src + side, dest + side)


def do_setup(setup, here, ctx):
    """Steps in this order: copy (from fixtures), files (inline), run (commands that must
    succeed), sql (statements on a store, by Python's sqlite3), chmod."""
    for dest, src in setup.get("copy", {}).items():
        name, _, rel = src.partition("/")
        path = os.path.join(ctx["work"], "fixtures", name, rel)
        if not os.path.exists(path):
            raise SetupError(f"fixture {name} has no {rel}")
        copy_in(path, os.path.join(here, dest))
    for path, content in setup.get("files", {}).items():
        path = os.path.join(here, path)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(content if isinstance(content, bytes) else content.encode())
    for step in setup.get("run", []):
        step = step if isinstance(step, dict) else {"argv": step}  # {argv, env, exit}: a command meant to fail
        argv = [expand(a, ctx) for a in step["argv"]]
        env = dict(os.environ, **{k: expand(v, ctx) for k, v in step.get("env", {}).items()})
        r = subprocess.run(argv, cwd=here, env=env, capture_output=True, timeout=300)
        if r.returncode != step.get("exit", 0):
            err = r.stderr.decode(errors="replace").strip().splitlines()
            raise SetupError(f"setup command exit {r.returncode}, expected {step.get('exit', 0)}: "
                             f"{' '.join(map(str, argv))}: {err[-1] if err else ''}")
    for db, statements in setup.get("sql", []):
        con = sqlite3.connect(os.path.join(here, db))
        try:
            con.executescript(statements)
            con.commit()
        except sqlite3.Error as e:
            raise SetupError(f"sql on {db}: {e}: {statements}")
        finally:
            con.close()
    for path, mode in setup.get("chmod", {}).items():
        os.chmod(os.path.join(here, path), mode)


def build_fixture(name, ctx, built):
    """Builds fixture NAME (and the fixtures it copies from) once; its error, or None."""
    if name in built:
        return built[name]
    if name not in table.FIXTURES:
        built[name] = f"no fixture {name}"
        return built[name]
    setup = table.FIXTURES[name]
    for dep in needed_fixtures(setup):
        if build_fixture(dep, ctx, built):
            built[name] = f"fixture {name} needs {dep}: {built[dep]}"
            return built[name]
    here = os.path.join(ctx["work"], "fixtures", name)
    os.makedirs(here)
    start = time.monotonic()
    try:
        do_setup(setup, here, dict(ctx, here=here))
        built[name] = None
    except (SetupError, subprocess.TimeoutExpired, OSError) as e:
        built[name] = f"fixture {name}: {e}"
    print(f"fixture {name}: {'built' if not built[name] else 'FAILED'} in "
          f"{time.monotonic() - start:.1f} s", flush=True)
    return built[name]


def digest(path):
    """sha256 of a file, or of a folder's names and bytes; None when absent."""
    if not os.path.lexists(path):
        return None
    h = hashlib.sha256()
    if os.path.isdir(path):
        for root, dirs, files in sorted(os.walk(path)):
            dirs.sort()
            for f in sorted(files):
                h.update(os.path.relpath(os.path.join(root, f), path).encode() + b"\0")
                h.update((digest(os.path.join(root, f)) or "").encode())
        return h.hexdigest()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def lacking(requires):
    for need in requires:
        if need == "mpirun" and not shutil.which("mpirun"):
            return "mpirun not found"
        if need == "mpirun" and os.environ.get("MMRL_PROBES_MPI", "1") == "0":
            return "this mmrl is built without MPI (MMRL_PROBES_MPI=0)"
        if need == "non-root" and os.geteuid() == 0:
            return "runs as root, whom file modes do not stop"
    return None


def first_line(text):
    lines = text.strip().splitlines()
    return lines[0][:200] if lines else "(empty)"


def run_probe(row, ctx, built):
    """None when the probe passes, else why it fails."""
    here = os.path.join(ctx["work"], row["id"])
    os.makedirs(here)
    ctx = dict(ctx, here=here)
    setup = row.get("setup", {})
    for name in needed_fixtures(setup):
        if build_fixture(name, ctx, built):
            return built[name]
    try:
        do_setup(setup, here, ctx)
        argv = [expand(a, ctx) for a in row["argv"]]
        env = dict(os.environ, **{k: expand(v, ctx) for k, v in row.get("env", {}).items()})
    except (SetupError, subprocess.TimeoutExpired, OSError) as e:
        return f"setup: {e}"
    before = {p: digest(os.path.join(here, p)) for p in row.get("unchanged", [])}
    limit = row.get("timeout", DEFAULT_TIMEOUT)
    start = time.monotonic()
    proc = subprocess.Popen(argv, cwd=here, env=env, stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, 9)
        proc.communicate()
        return f"no answer within {limit} s"
    seconds = time.monotonic() - start
    out, err = out.decode(errors="replace"), err.decode(errors="replace")
    with open(os.path.join(here, "stdout.txt"), "w") as f:
        f.write(out)
    with open(os.path.join(here, "stderr.txt"), "w") as f:
        f.write(err)
    why = []
    want = row.get("exit", 2)
    code = proc.returncode
    if not (code == want or (want == "nonzero" and code != 0)):
        why.append(f"exit {code}, expected {want}")
    says = row.get("says", [])
    stream = row.get("stream", "stderr")
    for text in [says] if isinstance(says, str) else says:
        if text not in (out if stream == "stdout" else err):
            why.append(f"{stream} lacks {text!r}")
    if "\x1b" in err:
        why.append("a raw ESC in stderr")
    if re.search(r"[0-9]{40}", err):
        why.append("a number of 40+ digits in stderr")
    for p, h in before.items():
        if digest(os.path.join(here, p)) != h:
            why.append(f"{p} changed")
    for p in row.get("absent", []):
        found = glob.glob(os.path.join(here, p), recursive=True)
        if found:
            why.append(f"{os.path.relpath(found[0], here)} exists")
    for p, text in row.get("file_contains", {}).items():
        body = open(os.path.join(here, p), errors="replace").read() if os.path.isfile(os.path.join(here, p)) else None
        if body is None or text not in body:
            why.append(f"{p} {'is absent' if body is None else 'lacks ' + repr(text)}")
    for p, text in row.get("file_lacks", {}).items():
        path = os.path.join(here, p)
        if not os.path.isfile(path):
            why.append(f"{p} is absent")
        elif text in open(path, errors="replace").read():
            why.append(f"{p} holds {text!r}")
    if why:
        return f"{'; '.join(why)} [{seconds:.1f} s; stderr: {first_line(err)}]"
    return None


def make_writable(path):
    """Undoes a probe's chmod so the work folder can be removed (as a user)."""
    for root, dirs, files in os.walk(path):
        for name in dirs + files:
            p = os.path.join(root, name)
            if not os.path.islink(p):
                os.chmod(p, os.stat(p).st_mode | stat.S_IWUSR | stat.S_IRUSR | stat.S_IXUSR * os.path.isdir(p))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mmrl")
    ap.add_argument("source_dir")
    ap.add_argument("work_dir")
    ap.add_argument("--only", nargs="+", metavar="ID", help="run only these probes")
    args = ap.parse_args()
    rows = table.PROBES
    ids = [r["id"] for r in rows]
    bad = [r["id"] for r in rows if set(r) - FIELDS or ids.count(r["id"]) > 1 or r.get("status") != "expect"]
    if bad:
        sys.exit(f"bad rows (unknown field, repeated id, or status not 'expect'): {bad}")
    if args.only:
        unknown = set(args.only) - set(ids)
        if unknown:
            sys.exit(f"no probe {sorted(unknown)}")
        rows = [r for r in rows if r["id"] in args.only]
    work = os.path.abspath(args.work_dir)
    if os.path.exists(work):
        make_writable(work)
        shutil.rmtree(work)
    os.makedirs(os.path.join(work, "fixtures"))
    src = os.path.abspath(args.source_dir)
    ctx = {"mmrl": os.path.abspath(args.mmrl), "src": src, "work": work,
           "smoke": os.path.join(src, "configs", "smoke.yaml")}
    built, tally, start = {}, {"PASS": 0, "FAIL": 0, "SKIP": 0}, time.monotonic()
    for row in rows:
        skip = lacking(row.get("requires", []))
        why = skip or run_probe(row, ctx, built)
        verdict = "SKIP" if skip else "FAIL" if why else "PASS"
        tally[verdict] += 1
        print(f"{verdict} {row['id']}" + (f": {why}" if why else ""), flush=True)
    print(f"{tally['PASS']} passed, {tally['FAIL']} failed, {tally['SKIP']} skipped of {len(rows)} "
          f"probes in {time.monotonic() - start:.0f} s")
    return 1 if tally["FAIL"] else 0


if __name__ == "__main__":
    sys.exit(main())
