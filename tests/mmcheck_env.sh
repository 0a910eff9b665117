# Sourced by the mmcheck_*.sh tests: the Python that sees Debian's PyYAML as $py, and exit 77
# (skipped) where the checker ($checker) or PyYAML is not there.
if [ ! -f "$checker" ]; then echo "skipped: no checker at $checker"; exit 77; fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if ! "$py" -c 'import yaml' 2>/dev/null; then echo "skipped: PyYAML missing"; exit 77; fi
