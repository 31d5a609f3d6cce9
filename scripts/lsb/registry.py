"""lsbench's structures and their keys as its registry declares them, read from the binary
(`lsbench structures --json`, harness/commands/structures_command.cpp): each key's default and
whether the canonical name writes it at its default. The one home of these facts is
harness/registry.cpp; the scripts ask it instead of copying them."""
import functools
import json
import subprocess
import sys

from lsb.paths import lsbench


@functools.lru_cache(maxsize=None)
def structures(who="lsb"):
    """{structure: {key: (default value, named at its default)}}; exits naming `who` when there is no
    lsbench binary or it cannot say."""
    path = lsbench(who=who)
    try:
        done = subprocess.run([path, "structures", "--json"], capture_output=True, text=True)
    except OSError as e:
        sys.exit("%s: cannot run %s (%s): set LSBENCH to an lsbench binary" % (who, path, e))
    if done.returncode != 0:
        sys.exit("%s: `%s structures --json` exited %d: %s (an lsbench from before the command? rebuild it)"
                 % (who, path, done.returncode, done.stderr.strip()))
    return {s["name"]: {k["key"]: (k["default"], k["canonical"]) for k in s["keys"]}
            for s in json.loads(done.stdout)["structures"]}


def default_of(structure, key, who="lsb"):
    """The default value of a structure's key, as the canonical name writes it ("128", "paper")."""
    return structures(who)[structure][key][0]


def named_keys(structure, params, leave_out=(), who="lsb"):
    """The "key=value" items of `params` (a params column or the part after NAME:) the canonical
    name writes, in their order, less the keys in `leave_out`: a key the canonical name leaves out
    at its default is dropped at that value ("share=0", "mode=paper")."""
    keys = structures(who).get(structure, {})
    out = []
    for item in (x for x in params.split(",") if x):
        key, _, value = item.partition("=")
        if key in leave_out or (key in keys and not keys[key][1] and value == keys[key][0]):
            continue
        out.append(item)
    return out
