#!/usr/bin/env bash
# No shell anywhere: every program vsbench starts gets an argument vector (cli/vsrun/
# child_process.h; subprocess with a list in Python), so that no folder name, path or option
# value is ever read as a command. Fails on a call of the C library's or Python's shell runners
# anywhere in the tree (this file excepted); names that merely end in "system", such as
# four_point_system(, and prose ("the system (...)") are not calls of it. The patterns are
# checked first on a table of lines they must and must not find.
#   no_shell.sh SOURCE_DIR
set -u
src=$1
patterns=(
  '(^|[^A-Za-z0-9_.])(std::|::)?system\('  # std::system(, ::system(, a bare system(
  '(^|[^A-Za-z0-9_])popen[[:space:]]*\('   # popen(, ::popen(
  'os\.system[[:space:]]*\('
  'shell[[:space:]]*=[[:space:]]*True'
)
self=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")

# Prints every hit under $1 (this file excepted); exit 1 when there is one.
scan() {
  local found=0 p hit file
  for p in "${patterns[@]}"; do
    while IFS= read -r hit; do
      file=${hit%%:*}
      [ "$(cd "$(dirname "$file")" && pwd)/$(basename "$file")" = "$self" ] && continue
      echo "no_shell: $hit"
      found=1
    done < <(grep -rInE "$p" "$1" --exclude-dir=.git --exclude-dir='build*' --exclude-dir=.venv \
               --exclude-dir=results --exclude-dir=__pycache__)
  done
  return $found
}

table=$(mktemp -d)
trap 'rm -rf "$table"' EXIT
fail=0
while IFS='|' read -r expect line; do
  printf '%s\n' "$line" > "$table/case.cpp"
  scan "$table" > /dev/null; rc=$?
  if { [ "$expect" = found ] && [ $rc = 0 ]; } || { [ "$expect" = clean ] && [ $rc != 0 ]; }; then
    echo "no_shell: FAIL: the patterns should have $expect: $line"
    fail=1
  fi
done <<'TABLE'
found|  const int rc = std::system(cmd.c_str());
found|  ::system("x");
found|  return system(cmd);
found|  FILE* f = popen(cmd, "r");
found|os.system("touch x")
found|subprocess.run(cmd, shell=True)
found|subprocess.run(cmd, shell = True)
clean|  const Eigen::Matrix A = four_point_system(h);
clean|  solver.system(3);
clean|building the system (`four_point_system`) takes 569 ns
clean|subprocess.run([python, "-m", "x"], check=True)
TABLE
[ $fail = 0 ] || exit 1

if ! scan "$src"; then
  echo "no_shell: FAILED: start programs with an argument vector (cli/vsrun/child_process.h), never a shell"
  exit 1
fi
echo "no_shell: no shell runner in $src (and the patterns find the 7 calls of their table, not the 4 others)"
