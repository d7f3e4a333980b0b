#!/usr/bin/env bash
# docs.commands (issue 19, "docs drift"): every command block (```sh) of README.md, docs/*.md,
# deploy/README.md and world/README.md is checked against the code.
#   - Every invocation of binn, binn-world or binn-robot (build/bin/… or installed) names
#     subcommands that exist, and every --option it uses is in that (sub)command's --help.
#   - Every repository path it names (world/…, bench/…, deploy/…, docs/…, and the installed
#     /usr/share/binn/scenarios/X, which is world/scenarios/X) exists.
#   - A block right after the line `<!-- doc-test: run -->` is run, line by line, in a scratch
#     folder where build/, world/ and bench/ are this checkout's: each line must exit 0.
# usage: docs_commands_check.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src=${1:?usage: docs_commands_check.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: docs_commands_check.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
for exe in binn binn-world binn-robot; do
  [ -x "$build/bin/$exe" ] || { echo "docs.commands: $build/bin/$exe is not built" >&2; exit 2; }
done

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
ln -s "$build" "$scratch/build"
ln -s "$src/world" "$scratch/world"
ln -s "$src/bench" "$scratch/bench"

errors=0 checked=0 ran=0 blocks=0
fail() {
  echo "docs.commands: $1" >&2
  errors=$((errors + 1))
}

# The --help of an executable and subcommand path ("binn plan") into $help, cached.
declare -A help_cache
load_help() {
  local key="$*"
  if [ -z "${help_cache[$key]+x}" ]; then
    local exe=$1
    shift
    help_cache[$key]=$("$build/bin/$exe" "$@" --help 2>&1 </dev/null)
  fi
  help=${help_cache[$key]}
}
# Whether word $1 is a subcommand of the path after it (CLI11 lists them under "Subcommands:",
# two spaces, then the name).
is_subcommand() {
  local word=$1
  shift
  load_help "$@"
  awk '/^Subcommands:/ {on = 1; next} on && /^  [a-z]/ {print $1}' <<<"$help" | grep -qxF -- "$word"
}

# One binn invocation: its words, the first being the executable's name.
check_invocation() {
  local where=$1
  shift
  local exe=$1
  shift
  local path=("$exe")
  # Descend into subcommands while the next word is one.
  while [ $# -gt 0 ] && [[ $1 != -* ]] && is_subcommand "$1" "${path[@]}"; do
    path+=("$1")
    shift
  done
  load_help "${path[@]}"
  local w opt
  for w in "$@"; do
    # [--law a|b], [--pd-only|--nn-only], --security=DIR: every --name in the word.
    for opt in $(grep -oE -- '--[a-z][a-z0-9-]*' <<<"$w"); do
      checked=$((checked + 1))
      grep -qE -- "(^|[^a-z0-9-])${opt}([^a-z0-9-]|$)" <<<"$help" ||
        fail "$where: '${path[*]}' has no option $opt (not in '${path[*]} --help')"
    done
  done
}

# Repository paths a line names.
check_paths() {
  local where=$1 line=$2 p rel
  for p in $(grep -oE '(^|[ =(])(world|bench|deploy|docs)/[A-Za-z0-9_./-]+' <<<"$line" | sed -E 's/^[ =(]//'); do
    [[ $p == */out* ]] && continue
    [ -e "$src/$p" ] || fail "$where: names $p, which is not in the repository"
  done
  for p in $(grep -oE '/usr/share/binn/scenarios/[A-Za-z0-9_.-]+' <<<"$line"); do
    rel=world/scenarios/${p#/usr/share/binn/scenarios/}
    [ -e "$src/$rel" ] || fail "$where: names $p, but $rel is not in the repository (the installed scenarios are world/scenarios)"
  done
}

# The binn invocations of a command line: its segments (split at && ; | ( )), each without
# leading VAR=value words and sudo.
check_line() {
  local where=$1 line=$2 seg
  check_paths "$where" "$line"
  while IFS= read -r seg; do
    read -ra words <<<"$seg"
    local i=0
    while [ $i -lt ${#words[@]} ] && { [[ ${words[$i]} == *=* && ${words[$i]} != -* ]] || [ "${words[$i]}" = sudo ]; }; do
      i=$((i + 1))
    done
    [ $i -lt ${#words[@]} ] || continue
    local first=${words[$i]}
    case "$first" in
      build/bin/binn | binn) check_invocation "$where" binn "${words[@]:$((i + 1))}" ;;
      build/bin/binn-world | binn-world) check_invocation "$where" binn-world "${words[@]:$((i + 1))}" ;;
      build/bin/binn-robot | binn-robot) check_invocation "$where" binn-robot "${words[@]:$((i + 1))}" ;;
    esac
  done < <(sed -E 's/(&&|;|\||\(|\))/\n/g' <<<"$line")
}

run_line() {
  local where=$1 line=$2 out rc
  ran=$((ran + 1))
  out=$(cd "$scratch" && timeout 120 bash -c "$line" 2>&1 </dev/null)
  rc=$?
  [ $rc -eq 0 ] || fail "$where: '$line' exited $rc (a block marked doc-test: run must exit 0): $(tail -3 <<<"$out")"
}

files=("$src/README.md" "$src"/docs/*.md "$src/deploy/README.md" "$src/world/README.md")
for f in "${files[@]}"; do
  rel=${f#"$src"/}
  in_block=0 run=0 prev="" n=0
  while IFS= read -r l || [ -n "$l" ]; do
    n=$((n + 1))
    if [ $in_block -eq 0 ]; then
      if [[ $l =~ ^\`\`\`(sh|bash)[[:space:]]*$ ]]; then
        in_block=1
        blocks=$((blocks + 1))
        run=0
        [[ $prev == "<!-- doc-test: run -->" ]] && run=1
      elif [[ $l == '```'* ]]; then
        in_block=2  # another language: skipped to its end
      fi
      prev=$l
      continue
    fi
    if [[ $l == '```'* ]]; then
      in_block=0
      prev=$l
      continue
    fi
    [ $in_block -eq 1 ] || continue
    cmd=$(sed -E 's/[[:space:]]+#.*$//; s/^[[:space:]]+//' <<<"$l")
    [ -z "$cmd" ] || [[ $cmd == '#'* ]] && continue
    check_line "$rel:$n" "$cmd"
    [ $run -eq 1 ] && run_line "$rel:$n" "$cmd"
  done <"$f"
done

echo "docs.commands: $blocks command blocks in ${#files[@]} files; $checked options checked against --help; $ran commands run; $errors error(s)"
[ $blocks -gt 10 ] || { echo "docs.commands: expected more than 10 command blocks: is the parser broken?" >&2; exit 1; }
[ $ran -gt 0 ] || { echo "docs.commands: no block marked '<!-- doc-test: run -->' was found" >&2; exit 1; }
[ $errors -eq 0 ]
