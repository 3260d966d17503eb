#!/usr/bin/env python3
"""Run every example a reader can copy: the commands in the Markdown docs and in `--help`.

Sources
  Markdown: README.md, configs/README.md, datasets/README.md, bench/README.md (or the files given
  with --markdown). --help: the "Examples:" part of `jointdyn --help` and of `jointdyn <cmd> --help`
  for every subcommand that `jointdyn --help` lists.

Which Markdown blocks are commands (everything else is text and is not run)
  - A fenced block with info string sh, bash, shell or zsh: every line is a command.
  - A fenced block with info string console or shell-session: lines starting with "$ " are
    commands, the other lines are the output they show.
  - A fenced block with no info string: commands when its first line (ignoring blank lines and
    "# ..." comments) starts with a command word: `jointdyn`, `build/src/jointdyn`, a file in
    the repository that is executable (scripts/bench, ./scripts/run), or a leading VAR=value
    followed by such a word. Otherwise (a directory tree, output) it is text.
  - An indented (4-space) block: commands when its first line starts with `jointdyn ` or
    `build/src/jointdyn `; otherwise (output, a formula, error messages) text.
  - A fenced block with info string python, py or pycon: Python run with the module's python3
    (--python, with --pythonpath prepended to PYTHONPATH so `import jointdyn` finds build/python).
    A block with ">>> " lines is a doctest (`python3 -m doctest`): its output lines must match
    what the code prints; otherwise the block is a script (`python3 -`) that must exit 0. Without
    --python the blocks are listed as illustrative (the module is not built, e.g. under ASan).
  - Any other info string (yaml, text, cpp, ...) is text.
  Within a command block: blank lines and lines starting with "#" are skipped; a line ending in a
  backslash is joined with the next; every remaining line is one command, run with bash.
  --help examples: every line under "Examples:" indented by two spaces is a command (backslash
  continuations joined); a subcommand's examples form one block.

Markers
  <!-- example: illustrative (REASON) -->   on the last non-blank line before a block: the block
      only illustrates (a Slurm array, a suite folder the reader makes, ssh) and is not run. It is
      listed with file:line and REASON, and counted.
  <!-- example: continues -->   the block runs after the previous command block of the same file,
      in the same folder (e.g. it validates the file the previous block fitted). Without it each
      block starts from its own clean copy of the repository.
  Trailing comment `# exit N` (or `# exit N: why`) on a command: the command is expected to exit
      with N instead of 0 (`# exit 1 on regression` is prose, not a marker).
  Trailing comment `# illustrative: REASON` on a command: that line alone is not run (listed,
      counted). This is the form --help texts use.
  Any other `<!-- example: ... -->` is an error, so a typo cannot silently skip a block.

How commands run
  Each block (with the blocks that continue it) runs in a fresh temporary folder T: the tracked
  files of --source (`git ls-files`, contents from the working tree) are copied to T/repo,
  T/shared links to the real shared folder (so `../shared/...` resolves), T/repo/build/src/jointdyn
  and T/bin/jointdyn link to --bin, and T/bin is first on PATH. Commands of a block run in order in
  T/repo; a failure does not stop the block, and later failures of the block say they came after
  it (the first one may be their cause). Blocks run --jobs at a time (default 2). When the shared
  folder is absent, the blocks that read ../shared (directly or through a config they name) are
  skipped and listed with that reason, as the C++ tests on the real recordings skip.

Exit status: 0 when every command exits as expected, 1 when one does not (each failure names the
file, line, command, exit code and the last lines of its stderr), 2 when the docs cannot be read
(unknown marker, unterminated fence, missing file).
"""
import argparse
import concurrent.futures
import dataclasses
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

DEFAULT_MARKDOWN = ["README.md", "configs/README.md", "datasets/README.md", "bench/README.md"]
SHELL_INFOS = {"sh", "bash", "shell", "zsh"}
CONSOLE_INFOS = {"console", "shell-session"}
PYTHON_INFOS = {"python", "py", "pycon"}
JOINTDYN_WORDS = ("jointdyn", "build/src/jointdyn", "./build/src/jointdyn")
MARKER_RE = re.compile(r"^\s*<!--\s*example:\s*(.*?)\s*-->\s*$")
FENCE_RE = re.compile(r"^( {0,3})(`{3,}|~{3,})\s*([^\s`]*)(.*)$")
EXIT_RE = re.compile(r"^exit\s+(\d+)\s*(?::.*)?$")
ILLUSTRATIVE_RE = re.compile(r"^illustrative\s*(?:\((.*)\)|:\s*(.*))?\s*$", re.S)
ENV_ASSIGN_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=\S*$")


class DocError(Exception):
    """The docs cannot be read (exit 2)."""


@dataclasses.dataclass
class Command:
    where: str  # "README.md:74" or "jointdyn fit --help:48 (src/cli/fit_command.cpp:202)"
    text: str
    expect: int = 0
    skip_reason: str = ""  # non-empty: illustrative line, not run


@dataclasses.dataclass
class Block:
    where: str
    origin: str  # file name (or "--help") for the per-file counts
    commands: list
    illustrative: str = ""  # reason, when the whole block only illustrates
    continues: bool = False


@dataclasses.dataclass
class Result:
    command: Command
    rc: int = None
    seconds: float = 0.0
    stdout: str = ""
    stderr: str = ""
    after: str = ""  # an earlier command of the same block that failed (it may be the cause)

    @property
    def ok(self):
        return self.rc == self.command.expect


def split_comment(line):
    """Returns (code, comment) where comment is the text after an unquoted `#` that starts a word."""
    quote = None
    i = 0
    while i < len(line):
        c = line[i]
        if quote:
            if c == "\\" and quote == '"':
                i += 2
                continue
            if c == quote:
                quote = None
        elif c == "\\":
            i += 2
            continue
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i].rstrip(), line[i + 1:].strip()
        i += 1
    return line.rstrip(), ""


def make_command(where, text):
    code, comment = split_comment(text)
    cmd = Command(where=where, text=text.strip())
    m = EXIT_RE.match(comment)
    if m:
        cmd.expect = int(m.group(1))
    m = ILLUSTRATIVE_RE.match(comment)
    if m and comment:
        cmd.skip_reason = (m.group(1) or m.group(2) or "illustrative").strip()
    if not code.strip():
        return None
    return cmd


def join_lines(numbered):
    """[(lineno, text)] -> [(first lineno, joined text)], joining trailing-backslash lines."""
    out = []
    pending = None
    for no, text in numbered:
        if pending is None:
            if not text.strip() or text.lstrip().startswith("#"):
                continue
            pending = [no, text.rstrip()]
        else:
            pending[1] = pending[1][:-1].rstrip() + " " + text.strip()
        if not pending[1].endswith("\\"):
            out.append(tuple(pending))
            pending = None
    if pending is not None:
        out.append((pending[0], pending[1].rstrip("\\").rstrip()))
    return out


def first_word_is_command(line, source):
    words = line.split()
    while words and ENV_ASSIGN_RE.match(words[0]):
        words = words[1:]
    if not words:
        return False
    w = words[0]
    if w in JOINTDYN_WORDS:
        return True
    path = os.path.join(source, w)
    return ("/" in w) and os.path.isfile(path) and os.access(path, os.X_OK)


def parse_marker(text, where):
    """Returns ("illustrative", reason) or ("continues", "")."""
    m = ILLUSTRATIVE_RE.match(text)
    if m:
        reason = (m.group(1) or m.group(2) or "").strip()
        if not reason:
            raise DocError(f"{where}: 'illustrative' marker without a reason: write "
                           "<!-- example: illustrative (why it cannot run) -->")
        return "illustrative", reason
    if text == "continues":
        return "continues", ""
    raise DocError(f"{where}: unknown example marker '{text}' (expected 'illustrative (REASON)' "
                   "or 'continues')")


def markdown_blocks(path, rel, source):
    """Returns (command blocks, number of text blocks) of one Markdown file."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    blocks, text_blocks = [], 0
    pending_marker = None  # (kind, reason, lineno)
    i = 0
    prev_blank = True

    def take_marker():
        nonlocal pending_marker
        marker, pending_marker = pending_marker, None
        return marker

    while i < len(lines):
        line = lines[i]
        no = i + 1
        m_marker = MARKER_RE.match(line)
        if m_marker:
            pending_marker = parse_marker(m_marker.group(1), f"{rel}:{no}") + (no,)
            i += 1
            prev_blank = False
            continue
        m_fence = FENCE_RE.match(line)
        if m_fence and not (m_fence.group(2)[0] == "`" and "`" in m_fence.group(4)):
            fence = m_fence.group(2)
            info = m_fence.group(3).lower()
            body = []
            j = i + 1
            while j < len(lines):
                if re.match(r"^ {0,3}" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$", lines[j]):
                    break
                body.append((j + 1, lines[j]))
                j += 1
            else:
                raise DocError(f"{rel}:{no}: code fence opened here is never closed")
            marker = take_marker()
            kind = "text"
            if info in SHELL_INFOS:
                kind = "shell"
            elif info in CONSOLE_INFOS:
                kind = "console"
            elif info in PYTHON_INFOS:
                kind = "python"
            elif info == "":
                first = next((t for _, t in body if t.strip() and not t.lstrip().startswith("#")), "")
                if first_word_is_command(first.strip(), source):
                    kind = "shell"
            if kind == "console":
                cmd_lines, in_cmd = [], False
                for lno, t in body:
                    if t.startswith("$ "):
                        cmd_lines.append((lno, t[2:]))
                        in_cmd = t.rstrip().endswith("\\")
                    elif in_cmd:
                        cmd_lines.append((lno, t))
                        in_cmd = t.rstrip().endswith("\\")
                body = cmd_lines
            add_block(blocks, kind, rel, no, body, marker)
            if kind == "text":
                text_blocks += 1
            i = j + 1
            prev_blank = False
            continue
        if prev_blank and (line.startswith("    ") or line.startswith("\t")) and line.strip():
            body = []
            j = i
            while j < len(lines) and (lines[j].startswith("    ") or lines[j].startswith("\t") or not lines[j].strip()):
                body.append((j + 1, lines[j].strip()))
                j += 1
            while body and not body[-1][1]:
                body.pop()
            marker = take_marker()
            first = body[0][1]
            kind = "shell" if first.split()[0] in JOINTDYN_WORDS else "text"
            add_block(blocks, kind, rel, no, body, marker)
            if kind == "text":
                text_blocks += 1
            i = j
            prev_blank = True
            continue
        if line.strip() and pending_marker is not None:
            raise DocError(f"{rel}:{pending_marker[2]}: example marker is not followed by a code block "
                           f"(line {no} is text)")
        prev_blank = not line.strip()
        i += 1
    if pending_marker is not None:
        raise DocError(f"{rel}:{pending_marker[2]}: example marker at the end of the file")
    return blocks, text_blocks


def python_command(where, lines):
    """A ```python block as one bash command: a doctest when it has >>> lines, else a script."""
    code = "\n".join(lines) + "\n"
    end = "JOINTDYN_PYTHON_EXAMPLE"
    if any(l.lstrip().startswith(">>> ") for l in lines):
        text = (f"cat > .python_example.txt <<'{end}'\n{code}{end}\n"
                '"$JOINTDYN_EXAMPLES_PYTHON" -m doctest .python_example.txt')
    else:
        text = f"\"$JOINTDYN_EXAMPLES_PYTHON\" - <<'{end}'\n{code}{end}"
    return Command(where=where, text=text, skip_reason="" if PYTHON["exe"] else PYTHON["missing"])


def add_block(blocks, kind, rel, no, body, marker):
    if kind == "text":
        if marker and marker[0] == "continues":
            raise DocError(f"{rel}:{marker[2]}: 'continues' marker before a block that is not commands")
        return
    if kind == "python":
        commands = [python_command(f"{rel}:{no}", [t for _, t in body])]
    else:
        commands = [c for c in (make_command(f"{rel}:{lno}", t) for lno, t in join_lines(body)) if c]
    if not commands:
        return
    block = Block(where=f"{rel}:{no}", origin=rel, commands=commands)
    if marker:
        if marker[0] == "illustrative":
            block.illustrative = marker[1]
        else:
            block.continues = True
    blocks.append(block)


def locate_in_sources(source, name, first_line):
    """Best effort: the src/cli file and line whose string literal holds this help example line."""
    code = split_comment(first_line.strip().rstrip("\\"))[0].strip()
    needle = code.replace("\\", "\\\\").replace('"', '\\"')
    cli = os.path.join(source, "src", "cli")
    if not os.path.isdir(cli):
        return ""
    own = f"{name}_command.cpp" if name else "main.cpp"
    names = sorted(n for n in os.listdir(cli) if n.endswith(".cpp"))
    for fname in sorted(names, key=lambda n: n != own):
        with open(os.path.join(cli, fname), encoding="utf-8", errors="replace") as f:
            for k, line in enumerate(f, 1):
                if needle in line:
                    return f"src/cli/{fname}:{k}"
    return ""


def help_examples(name, help_text, source):
    """The commands under "Examples:" of one --help output, as one Block (or None)."""
    lines = help_text.split("\n")
    try:
        start = next(k for k, t in enumerate(lines) if t.strip() == "Examples:")
    except StopIteration:
        return None
    body = []
    for k in range(start + 1, len(lines)):
        t = lines[k]
        if t.strip() and not t.startswith("  "):
            break
        body.append((k + 1, t))
    label = f"jointdyn {name + ' ' if name else ''}--help"
    commands = []
    for lno, t in join_lines(body):
        loc = locate_in_sources(source, name, lines[lno - 1])
        c = make_command(f"{label}:{lno}" + (f" ({loc})" if loc else ""), t)
        if c:
            commands.append(c)
    if not commands:
        return None
    return Block(where=f"{label}:{start + 1}", origin="--help", commands=commands)


def subcommands(main_help):
    names, in_section = [], False
    for t in main_help.split("\n"):
        if t.strip().upper().startswith("SUBCOMMANDS"):
            in_section = True
            continue
        if in_section:
            if not t.strip() or not t.startswith(" "):
                if names:
                    break
                continue
            names.append(t.split()[0])
    return names


def help_blocks(binary, source):
    def run_help(args):
        p = subprocess.run([binary] + args + ["--help"], capture_output=True, text=True, timeout=60)
        if p.returncode != 0:
            raise DocError(f"`jointdyn {' '.join(args)} --help` exited {p.returncode}: {p.stderr.strip()}")
        return p.stdout
    main_help = run_help([])
    blocks = []
    block = help_examples("", main_help, source)
    if block:
        blocks.append(block)
    names = subcommands(main_help)
    if not names:
        raise DocError("`jointdyn --help` lists no subcommands (no SUBCOMMANDS section)")
    for name in names:
        block = help_examples(name, run_help([name]), source)
        if block:
            blocks.append(block)
    return blocks, names


def needs_shared(text, source):
    """Whether a command reads ../shared: it names it, or names a repository file that does."""
    if "../shared" in text:
        return True
    for word in text.split():
        path = os.path.join(source, word.strip("'\""))
        if os.path.isfile(path) and os.path.getsize(path) < 1_000_000:
            with open(path, encoding="utf-8", errors="replace") as f:
                if "../shared" in f.read():
                    return True
    return False


def tracked_files(source):
    try:
        out = subprocess.run(["git", "-C", source, "ls-files", "-z"], capture_output=True, check=True).stdout
        return [p for p in out.decode().split("\0") if p]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for root, dirs, names in os.walk(source):
            dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(root, n), source) for n in names]
        return files


def make_copy(source, files, binary, shared):
    base = tempfile.mkdtemp(prefix="jointdyn-examples-")
    repo = os.path.join(base, "repo")
    for rel in files:
        src = os.path.join(source, rel)
        if not os.path.lexists(src):
            continue  # deleted in the working tree
        dst = os.path.join(repo, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst, follow_symlinks=False)
    os.makedirs(os.path.join(repo, "build", "src"), exist_ok=True)
    os.symlink(binary, os.path.join(repo, "build", "src", "jointdyn"))
    os.makedirs(os.path.join(base, "bin"))
    os.symlink(binary, os.path.join(base, "bin", "jointdyn"))
    if shared and os.path.isdir(shared):
        os.symlink(shared, os.path.join(base, "shared"))
    return base, repo


# The python3 (and the folder holding the jointdyn module) that ```python blocks run with.
PYTHON = {"exe": "", "path": "", "missing": "no --python given (the Python module is not built)"}


def run_group(group, ctx):
    """Runs the blocks of one group in order in one fresh copy; returns [Result]."""
    base, repo = make_copy(ctx.source, ctx.files, ctx.binary, ctx.shared)
    env = dict(os.environ)
    env["PATH"] = os.path.join(base, "bin") + os.pathsep + env.get("PATH", "")
    if PYTHON["exe"]:
        env["JOINTDYN_EXAMPLES_PYTHON"] = PYTHON["exe"]
        env["PYTHONPATH"] = os.pathsep.join(p for p in (PYTHON["path"], env.get("PYTHONPATH", "")) if p)
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    results, failed = [], None
    try:
        for block in group:
            for cmd in block.commands:
                if cmd.skip_reason:
                    continue
                t0 = time.monotonic()
                try:
                    p = subprocess.run(["bash", "-o", "pipefail", "-c", cmd.text], cwd=repo, env=env,
                                       capture_output=True, text=True, timeout=ctx.timeout,
                                       stdin=subprocess.DEVNULL)
                    r = Result(cmd, rc=p.returncode, stdout=p.stdout, stderr=p.stderr)
                except subprocess.TimeoutExpired as e:
                    r = Result(cmd, rc=-1, stderr=f"timed out after {ctx.timeout} s\n"
                               + (e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")))
                r.seconds = time.monotonic() - t0
                results.append(r)
                status = "ok  " if r.ok else "FAIL"
                print(f"{status} {r.seconds:6.1f} s  {cmd.where}: {cmd.text}"
                      + (f"  [exit {r.rc}, expected {cmd.expect}]" if not r.ok or cmd.expect else ""), flush=True)
                if not r.ok:
                    r.after = failed
                    failed = failed or cmd.where
    finally:
        if not ctx.keep:
            shutil.rmtree(base, ignore_errors=True)
        else:
            print(f"     (kept {base})", flush=True)
    return results


def tail(text, n):
    lines = [l for l in text.rstrip().split("\n") if l.strip()]
    return lines[-n:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="See the top of this script for the extraction rule and the markers.")
    ap.add_argument("--bin", required=True, help="the built jointdyn binary")
    ap.add_argument("--source", required=True, help="the repository root (its tracked files are copied)")
    ap.add_argument("--shared", help="the shared folder that ../shared means (default: SOURCE/../shared)")
    ap.add_argument("--markdown", action="append",
                    help="Markdown file relative to SOURCE (repeatable; default: the four READMEs)")
    ap.add_argument("--no-help", action="store_true", help="skip the --help examples")
    ap.add_argument("--jobs", type=int, default=2, help="blocks run at the same time (default 2)")
    ap.add_argument("--timeout", type=float, default=300, help="seconds per command (default 300)")
    ap.add_argument("--list", action="store_true", help="print the extracted commands, run nothing")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folders")
    ap.add_argument("--python", help="python3 that runs the ```python blocks (default: they are not run)")
    ap.add_argument("--pythonpath", help="folder with the jointdyn module (build/python), put first on PYTHONPATH")
    args = ap.parse_args()
    if args.python:
        PYTHON["exe"] = args.python
        PYTHON["path"] = os.path.abspath(args.pythonpath) if args.pythonpath else ""

    source = os.path.abspath(args.source)
    binary = os.path.abspath(args.bin)
    shared = os.path.abspath(args.shared or os.path.join(source, "..", "shared"))
    t_start = time.monotonic()
    try:
        if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
            raise DocError(f"--bin {binary}: not an executable file")
        blocks, text_counts, origins = [], {}, []
        for rel in args.markdown or DEFAULT_MARKDOWN:
            path = os.path.join(source, rel)
            if not os.path.isfile(path):
                raise DocError(f"{rel}: no such file under {source}")
            b, n_text = markdown_blocks(path, rel, source)
            blocks += b
            text_counts[rel] = n_text
            origins.append(rel)
        sub_names = []
        if not args.no_help:
            b, sub_names = help_blocks(binary, source)
            blocks += b
            origins.append("--help")
    except DocError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    # Without the shared folder, blocks that read ../shared (directly or through a config they
    # name) are skipped and listed, as the C++ tests on the real recordings skip.
    if not os.path.isdir(shared):
        last_skipped = {}
        for b in blocks:
            if b.illustrative:
                continue
            if any(needs_shared(c.text, source) for c in b.commands) or (b.continues and last_skipped.get(b.origin)):
                b.illustrative = f"needs ../shared, absent here ({shared})"
            last_skipped[b.origin] = bool(b.illustrative)

    # Groups: a block with `continues` joins the previous command block of the same file.
    groups = []
    for b in blocks:
        if b.illustrative:
            continue
        if b.continues:
            prev = next((g for g in reversed(groups) if g[0].origin == b.origin), None)
            if prev is None:
                print(f"error: {b.where}: 'continues' but no earlier command block in {b.origin}", file=sys.stderr)
                return 2
            prev.append(b)
        else:
            groups.append([b])
    skipped_blocks = [b for b in blocks if b.illustrative]
    skipped_lines = [c for b in blocks if not b.illustrative for c in b.commands if c.skip_reason]

    if args.list:
        for b in blocks:
            tag = f"illustrative ({b.illustrative})" if b.illustrative else ("continues" if b.continues else "block")
            print(f"{b.where}: {tag}")
            for c in b.commands:
                extra = f"  [skip: {c.skip_reason}]" if c.skip_reason else (f"  [exit {c.expect}]" if c.expect else "")
                print(f"    {c.where}: {c.text}{extra}")
        return 0

    class Ctx:
        pass
    ctx = Ctx()
    ctx.source, ctx.binary, ctx.shared = source, binary, shared
    ctx.files, ctx.timeout, ctx.keep = tracked_files(source), args.timeout, args.keep
    if not os.path.isdir(shared):
        print(f"note: {shared} does not exist: the examples that read ../shared are skipped", flush=True)
    print(f"running {sum(len(b.commands) for g in groups for b in g) - len(skipped_lines)} example commands "
          f"in {len(groups)} blocks, {args.jobs} at a time (subcommands with --help examples: "
          f"{', '.join(sub_names) if sub_names else 'none'})", flush=True)
    # Longest first: blocks that run `bench` over a suite take most of the time.
    slow = re.compile(r"\bbench\s+(?!--merge)\S")
    order = sorted(range(len(groups)), key=lambda k: -sum(bool(slow.search(c.text))
                                                            for b in groups[k] for c in b.commands))
    results = [None] * len(groups)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(run_group, groups[k], ctx): k for k in order}
        for f in concurrent.futures.as_completed(futures):
            results[futures[f]] = f.result()
    flat = [r for rs in results for r in rs]
    failures = [r for r in flat if not r.ok]
    wall = time.monotonic() - t_start

    print("\n== examples ==")
    for origin in origins:
        rs = [r for r in flat if (r.command.where.startswith(origin + ":") if origin != "--help"
                                  else r.command.where.startswith("jointdyn "))]
        ran = rs
        n_ill = sum(len(b.commands) for b in skipped_blocks if b.origin == origin) + \
            sum(1 for b in blocks if b.origin == origin and not b.illustrative
                for c in b.commands if c.skip_reason)
        extra = f", {text_counts[origin]} text blocks (not commands)" if origin in text_counts else ""
        print(f"{origin}: {len(ran)} run, {sum(r.ok for r in ran)} passed, {n_ill} illustrative{extra}")
    if skipped_blocks or skipped_lines:
        print("illustrative (not run):")
        for b in skipped_blocks:
            n = len(b.commands)
            print(f"  {b.where}: block of {n} command{'s' if n != 1 else ''}: {b.illustrative}")
        for c in skipped_lines:
            print(f"  {c.where}: {c.skip_reason}: {c.text}")
    n_ill_cmds = sum(len(b.commands) for b in skipped_blocks) + len(skipped_lines)
    print(f"examples: {len(flat)} run, {len(failures)} failed, "
          f"{n_ill_cmds} illustrative ({len(skipped_blocks)} blocks, {len(skipped_lines)} lines) not run; "
          f"wall time {wall:.1f} s")
    if failures:
        print("\n== failures ==")
        for r in failures:
            print(f"{r.command.where}: {r.command.text}")
            print(f"  exit {r.rc}, expected {r.command.expect}"
                  + (f" (after the failure of {r.after} in the same block, which may be the cause)" if r.after else ""))
            err = tail(r.stderr, 8)
            if err:
                print("  stderr (last lines):")
                print("\n".join("    " + l for l in err))
            else:
                out = tail(r.stdout, 8)
                print("  stderr empty; stdout (last lines):")
                print("\n".join("    " + l for l in out))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
