# Shared set-up of the CLI tests, sourced as the first command of each script:
#     source "$(dirname "$0")/common.bash" "$@"
# (not a test itself: CMake runs tests/cli/*.sh only). Sets bin (the srmesh binary, $1), tmp (a
# scratch directory removed on exit) and failures, and defines fail and expect.
set -u
bin=${1:?usage: $(basename "$0") /path/to/srmesh}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

# fail MESSAGE: records a failure
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# expect CODE ARGS...: runs srmesh with ARGS (stdout in $tmp/out, stderr in $tmp/err) and
# checks the exit code
expect() {
    local want=$1
    shift
    "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
    local got=$?
    if [ "$got" -ne "$want" ]; then
        fail "srmesh $* exited $got, expected $want"
        sed 's/^/  | /' "$tmp/err" >&2
    fi
}
