"""Checks the commit messages since the rule began (CONTRIBUTING.md, "Commits").

  python3 scripts/lsb check commits [REV]     (default: the commits after 2e64676, where the rule began)

Every commit of REV..HEAD that is not a merge must have a subject of at most 72 characters that
does not end with a full stop, then a blank line, then a body (the evidence). Older commits are
left as they are: committed results cite them. Prints one line per breach and exits 1 when
there is any; exits 0 with a note when the history does not reach REV (a shallow clone).
Python 3 standard library only.
"""
import subprocess

from lsb.paths import ROOT

RULE_BEGAN = "2e64676fa19c4e95da45f3c7db6aabbb1fec1662"
MAX_SUBJECT = 72


def git(root, *args):
    return subprocess.run(["git", "-C", root, *args], capture_output=True, text=True)


def messages(root, base):
    """(sha, message) of every non-merge commit in base..HEAD, oldest first."""
    log = git(root, "log", "--no-merges", "--reverse", "--format=%H%x00%B%x01", base + "..HEAD")
    if log.returncode != 0:
        raise RuntimeError(log.stderr.strip())
    for entry in log.stdout.split("\x01"):
        entry = entry.strip("\n")
        if entry:
            sha, message = entry.split("\x00", 1)
            yield sha, message


def breaches(message):
    lines = message.rstrip("\n").split("\n")
    subject, out = lines[0], []
    if len(subject) > MAX_SUBJECT:
        out.append("subject is %d characters (at most %d)" % (len(subject), MAX_SUBJECT))
    if subject.endswith("."):
        out.append("subject ends with a full stop")
    if len(lines) >= 2 and lines[1].strip():
        out.append("no blank line after the subject")
    elif not any(line.strip() for line in lines[2:]):
        out.append("no body (the evidence: what was measured, how, the counts)")
    return out


def main(argv):
    if len(argv) > 2 or argv[1:] in (["-h"], ["--help"]):
        print(__doc__)
        return 2
    root = ROOT
    base = argv[1] if len(argv) == 2 else RULE_BEGAN
    if git(root, "cat-file", "-e", base + "^{commit}").returncode != 0:
        print("check commits: %s is not in this clone's history; nothing checked" % base[:12])
        return 0
    found = 0
    for sha, message in messages(root, base):
        for problem in breaches(message):
            print("%s %s: %s" % (sha[:12], message.split("\n", 1)[0][:60], problem))
            found += 1
    if found:
        print("check commits: %d breach(es) of CONTRIBUTING.md, \"Commits\"" % found)
        return 1
    return 0
