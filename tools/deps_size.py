#!/usr/bin/python3
"""What tools/install-deps fetches on a fresh Debian 12: the download and installed size of the
packages it names, with their dependencies, less what a minimal Debian 12 already has.

    deps_size.py [--markdown] PACKAGE...        (tools/install-deps --download-size passes its list)

A minimal Debian 12 is debootstrap's minbase (and so Debian's container image): every package of
priority required, and apt, with their dependencies. apt-get resolves that set against an empty
dpkg status, then resolves PACKAGE... (without recommends, as install-deps installs them)
against a dpkg status that holds only that set, and prints the URIs it would fetch with their
sizes (`--print-uris`); the installed sizes are the packages' Installed-Size. Nothing is
downloaded or installed, this machine's own packages play no part, and apt's caches are left
alone; the versions are those of this machine's package lists (run apt-get update first), whose
date the output gives. Exit status 0, or 1 with apt's message.
"""
import glob
import os
import re
import subprocess
import sys
import tempfile
import textwrap
from email.utils import parsedate_to_datetime

LISTS = "/var/lib/apt/lists"


def apt_options(state):
    """apt-get options that make it see STATE/status as the installed packages and touch no
    file of this machine's apt: no lock, no binary cache, an archive cache of its own."""
    os.makedirs(os.path.join(state, "archives", "partial"), exist_ok=True)
    return ["-o", f"Dir::State::status={os.path.join(state, 'status')}",
            "-o", f"Dir::State::extended_states={os.path.join(state, 'extended_states')}",
            "-o", f"Dir::Cache::Archives={os.path.join(state, 'archives')}",
            "-o", "Dir::Cache::pkgcache=", "-o", "Dir::Cache::srcpkgcache=",
            "-o", "Debug::NoLocking=1", "-o", "APT::Install-Recommends=false"]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True,
                       env=dict(os.environ, LC_ALL="C.UTF-8"))
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[:2])} ... failed: {p.stderr.strip() or p.stdout.strip()}")
    return p.stdout


def required_packages():
    """Every package of priority required in the package lists."""
    names = set()
    package = None
    for line in run(["apt-cache", "dumpavail"]).splitlines():
        if line.startswith("Package: "):
            package = line.split(None, 1)[1]
        elif line == "Priority: required" and package:
            names.add(package)
    return sorted(names)


INST = re.compile(r"^Inst (\S+) \((\S+) .*\[(\S+)\]\)")


def resolve(state, packages):
    """[(name, version, arch)] apt-get would install on STATE's status for PACKAGES."""
    out = run(["apt-get", *apt_options(state), "-s", "install", *packages])
    return [m.groups() for m in map(INST.match, out.splitlines()) if m]


def stanzas(packages):
    """{(name, version): its Packages stanza} for [(name, version, arch)]."""
    if not packages:
        return {}
    out = run(["apt-cache", "show", *(f"{n}={v}" for n, v, _ in packages)])
    found = {}
    for block in out.split("\n\n"):
        fields = dict(re.findall(r"^([\w-]+): (.*)$", block, re.M))
        key = (fields.get("Package"), fields.get("Version"))
        if key[0] and key not in found:
            found[key] = block.strip("\n")
    return found


def write_status(state, base):
    """STATE/status holding BASE as installed."""
    with open(os.path.join(state, "status"), "w", encoding="utf-8") as f:
        for key, block in stanzas(base).items():
            lines = [line for line in block.splitlines()
                     if not line.startswith(("Status:", "Filename:", "Size:", "MD5sum:",
                                             "SHA256:", "Description-md5:"))]
            lines.insert(1, "Status: install ok installed")
            f.write("\n".join(lines) + "\n\n")


def fetched(state, packages):
    """[(file name, bytes)] of the archives apt-get would fetch for PACKAGES on STATE."""
    out = run(["apt-get", *apt_options(state), "--print-uris", "-qq", "install", *packages])
    files = []
    for line in out.splitlines():
        m = re.match(r"^'[^']+' (\S+) (\d+) ", line + " ")
        if m:
            files.append((m.group(1), int(m.group(2))))
    return files


def lists_date():
    """The newest Date: of this machine's release files, and Debian's point release."""
    dates, version = [], None
    for path in glob.glob(os.path.join(LISTS, "*Release")):
        with open(path, encoding="utf-8", errors="replace") as f:
            head = f.read(4096)
        d = re.search(r"^Date: (.*)$", head, re.M)
        if d:
            dates.append(d.group(1).strip())
        v = re.search(r"^Version: (\d+\.\d+)$", head, re.M)
        if v and (version is None or float(v.group(1)) > float(version)):
            version = v.group(1)
    newest = max((parsedate_to_datetime(d) for d in dates), default=None)
    return (newest.strftime("%Y-%m-%d") if newest else "unknown"), version


def measure(packages):
    with tempfile.TemporaryDirectory(prefix="deps-size-") as tmp:
        empty = os.path.join(tmp, "empty")
        os.makedirs(empty)
        open(os.path.join(empty, "status"), "w").close()
        base = resolve(empty, required_packages() + ["apt"])
        if not base:
            raise RuntimeError("apt-get resolved no minimal system: no package lists? "
                               "(apt-get update)")
        minimal = os.path.join(tmp, "minimal")
        os.makedirs(minimal)
        write_status(minimal, base)
        install = resolve(minimal, packages)
        files = fetched(minimal, packages)
        installed_kb = 0
        for block in stanzas(install).values():
            m = re.search(r"^Installed-Size: (\d+)$", block, re.M)
            installed_kb += int(m.group(1)) if m else 0
    date, version = lists_date()
    return {"base": len(base), "packages": len(install), "files": len(files),
            "download_bytes": sum(size for _, size in files), "installed_bytes": installed_kb * 1024,
            "named": len(packages), "lists_date": date, "debian": version,
            "arch": run(["dpkg", "--print-architecture"]).strip()}


def text(r, markdown):
    mb = lambda b: f"{b / 1e6:.0f} MB"  # noqa: E731  (apt's units: 1 MB = 10^6 bytes)
    code = (lambda s: f"`{s}`") if markdown else (lambda s: s)
    return (f"On a fresh Debian {r['debian'] or '12'} ({r['arch']}), {code('tools/install-deps')} "
            f"downloads {mb(r['download_bytes'])} ({r['packages']} packages: the {r['named']} it "
            f"names and their dependencies, without recommends) and they take "
            f"{mb(r['installed_bytes'])} installed. Measured by "
            f"{code('tools/install-deps --download-size')} with the package lists of "
            f"{r['lists_date']}: {code('apt-get --print-uris')} against a dpkg status holding "
            f"only a minimal Debian 12 (minbase: the packages of priority required and apt, "
            f"{r['base']} with their dependencies), so this machine's own packages play no part; "
            "1 MB = 10⁶ bytes.")


def main():
    args = sys.argv[1:]
    markdown = bool(args) and args[0] == "--markdown"
    packages = args[1:] if markdown else args
    if not packages:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        r = measure(packages)
    except RuntimeError as e:
        print(f"deps_size: {e}", file=sys.stderr)
        return 1
    print(textwrap.fill(text(r, markdown), 100, break_long_words=False, break_on_hyphens=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
