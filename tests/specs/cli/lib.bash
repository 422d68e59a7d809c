# Sourced by the CLI test scripts, each run as `NAME.sh VSRUN TESTS_SPECS_DIR SCRATCH`:
#   VSRUN, S        the vsrun binary and the script's scratch folder
#   check D E A     one check: "ok: D" when A equals E, else "FAIL: D: expected E, got A"
#   fail MESSAGE    one failed check
#   finish          the script's end: exit 1 after any failed check, else 0
VSRUN=$1
S=$3
fails=0
check() {
  if [ "$2" != "$3" ]; then echo "FAIL: $1: expected $2, got $3"; fails=$((fails + 1))
  else echo "ok: $1"; fi
}
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
finish() {
  if [ $fails -gt 0 ]; then echo "$(basename "$0" .sh): $fails failure(s)"; exit 1; fi
  echo "$(basename "$0" .sh): all checks passed"
  exit 0
}
