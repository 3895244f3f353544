#!/usr/bin/env bash
# `cargo`, `magbed`, `python3` and `pip` as the documented commands meet them inside
# tests/readme_commands.rs, which links this script under those names on a PATH of its own.
#
# - `cargo run [--release] [-q] [--bin B | --example E] -- ARGS` runs the binary that cargo
#   would run, already built by the test build (README_BIN_<name>); without --bin it is the
#   package's `default-run` (README_DEFAULT_RUN, read from Cargo.toml by the test; empty when
#   Cargo.toml names none, and then this fails with cargo's own message). An example runs from
#   README_EXAMPLES when the test build holds it; otherwise its source must exist.
# - `magbed ARGS` (the installed binary) is the same binary.
# - What would run long is shortened, and only that: `magbed run` gets the end time
#   README_END_TIME instead of its own; `validate_table_5_1` gets 100 beads and 0.02 s.
# - `cargo test`, `cargo install`, `cargo build`, `cargo bench` are not run from inside the
#   test suite; `pip` installs nothing; `python3` runs only when VTK's wheel is importable.
set -u
me=$(basename "$0")

note() { echo "readme test: $*" >&2; }

shorten_and_exec() {
    local name=$1
    shift
    local var="README_BIN_$name"
    local exe=${!var:-}
    if [ -z "$exe" ]; then
        echo "error: no bin target named \`$name\` in this package" >&2
        exit 101
    fi
    local args=()
    if [ "$name" = magbed ] && [ "${1:-}" = run ]; then
        while [ $# -gt 0 ]; do
            case "$1" in
                --end-time) shift ;;
                --end-time=*) ;;
                *) args+=("$1") ;;
            esac
            shift
        done
        args+=(--end-time "$README_END_TIME")
    elif [ "$name" = validate_table_5_1 ]; then
        while [ $# -gt 0 ]; do
            case "$1" in
                --time | --avg | --n) shift ;;
                --time=* | --avg=* | --n=*) ;;
                *) args+=("$1") ;;
            esac
            shift
        done
        args+=(--n 100 --time 0.02 --avg 0.01)
    else
        args=("$@")
    fi
    exec "$exe" "${args[@]}"
}

case "$me" in
    magbed) shorten_and_exec magbed "$@" ;;
    pip | pip3)
        note "not installing anything: pip $*"
        exit 0
        ;;
    python3)
        PATH=${PATH#*:} # this shim's folder comes first
        if python3 -c 'import vtk' 2>/dev/null; then
            exec python3 "$@"
        fi
        note "VTK's Python wheel is not installed here; not run: python3 $*"
        exit 0
        ;;
    cargo) ;;
    *)
        note "unexpected name $me"
        exit 97
        ;;
esac

sub=${1:-}
shift || true
case "$sub" in
    run) ;;
    test | install | build | bench)
        note "not run from inside the test suite: cargo $sub $*"
        exit 0
        ;;
    *)
        note "unexpected cargo command: cargo $sub $*"
        exit 97
        ;;
esac

kind=bin
name=""
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    case "$1" in
        --release | -q | --quiet) ;;
        --bin)
            name=$2
            shift
            ;;
        --example)
            kind=example
            name=$2
            shift
            ;;
        *)
            note "unknown cargo run option $1"
            exit 98
            ;;
    esac
    shift
done
[ $# -gt 0 ] && shift # the `--`

if [ "$kind" = example ]; then
    if [ -x "$README_EXAMPLES/$name" ]; then
        exec "$README_EXAMPLES/$name" "$@"
    fi
    if [ -f "examples/$name.rs" ]; then
        note "example $name not built by this test build (\`cargo test\` builds it); its source examples/$name.rs exists"
        exit 0
    fi
    echo "error: no example target named \`$name\`" >&2
    exit 101
fi

if [ -z "$name" ]; then
    if [ -z "$README_DEFAULT_RUN" ]; then
        echo "error: \`cargo run\` could not determine which binary to run. Use the \`--bin\` option to specify a binary, or the \`default-run\` manifest key." >&2
        exit 101
    fi
    name=$README_DEFAULT_RUN
fi
shorten_and_exec "$name" "$@"
