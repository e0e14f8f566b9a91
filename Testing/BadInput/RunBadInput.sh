#!/usr/bin/env bash
# Runs one application on bad input and checks what it did: exit status 1 (not 0, not a signal),
# exactly one line on stderr matching a POSIX extended regex, nothing written to the output
# directory, whether it did not exist before or held a file of its own (which must be untouched).
#
#   RunBadInput.sh row MANIFEST FILE APP RENDER INSPECT SOURCE_DIR WORK_DIR
#       the manifest row of FILE (Testing/Data/BadInput/expected.tsv), through APP (render | inspect)
#   RunBadInput.sh command REGEX WORK_DIR -- COMMAND...
#       any command line; the literal word @OUT@ in it is the output directory
set -u

fail()
{
  echo "FAIL: $*" >&2
  exit 1
}

# check REGEX WORK_DIR COMMAND... (with @OUT@ standing for the output directory)
check()
{
  local regex=$1 work=$2
  shift 2
  rm -rf "$work"
  mkdir -p "$work"
  local out="$work/out" sentinel_text="written before the failing run; must survive it"
  local pass
  for pass in absent existing; do
    rm -rf "$out"
    if [ "$pass" = existing ]; then
      mkdir -p "$out"
      printf '%s\n' "$sentinel_text" > "$out/sentinel.txt"
    fi
    local args=() a
    for a in "$@"; do
      args+=("${a//@OUT@/$out}")
    done
    echo "run ($pass output directory): ${args[*]}"
    "${args[@]}" > "$work/stdout" 2> "$work/stderr"
    local rc=$?
    local err
    err=$(cat "$work/stderr")
    [ "$rc" -ne 0 ] || fail "exit status 0, expected 1; stderr: $err"
    [ "$rc" -lt 128 ] || fail "killed by signal $((rc - 128)); stderr: $err"
    [ "$rc" -eq 1 ] || fail "exit status $rc, expected 1; stderr: $err"
    local lines
    lines=$(grep -c '' "$work/stderr")
    [ "$lines" -eq 1 ] || fail "expected one line on stderr, got $lines:"$'\n'"$err"
    [[ "$err" =~ $regex ]] || fail "stderr does not match '$regex': $err"
    if [ "$pass" = absent ]; then
      if [ -e "$out" ]; then
        local left
        left=$(find "$out" -mindepth 1)
        [ -z "$left" ] || fail "a failed run left files behind: $left"
      fi
    else
      local left
      left=$(find "$out" -mindepth 1 ! -path "$out/sentinel.txt")
      [ -z "$left" ] || fail "a failed run left files behind: $left"
      [ "$(cat "$out/sentinel.txt" 2> /dev/null)" = "$sentinel_text" ] || fail "the pre-existing $out/sentinel.txt was changed or removed"
    fi
    echo "failed as expected: $err"
  done
}

mode=${1:-}
shift || true
case "$mode" in
  row)
    [ $# -eq 7 ] || fail "usage: $0 row MANIFEST FILE APP RENDER INSPECT SOURCE_DIR WORK_DIR"
    manifest=$1 file=$2 app=$3 render=$4 inspect=$5 source=$6 work=$7
    row=$(awk -F'\t' -v f="$file" '$1 == f { print; exit }' "$manifest")
    [ -n "$row" ] || fail "$file has no row in $manifest"
    IFS=$'\t' read -r _ regex apps extra <<< "$row"
    [[ ",$apps," == *",$app,"* ]] || fail "$file is not listed for $app in $manifest"
    input="$(dirname "$manifest")/$file"
    extra_args=()
    if [ -n "${extra:-}" ]; then
      read -r -a extra_args <<< "$extra"
    fi
    scene=$source/Data/Scenes/lca.scene.json
    views=$source/Data/Views/lca-small.views.json
    case "$app:$file" in
      render:*.scene.json) check "$regex" "$work" "$render" "$input" --views "$views" -o @OUT@ "${extra_args[@]}" ;;
      render:*.views.json) check "$regex" "$work" "$render" "$scene" --views "$input" -o @OUT@ "${extra_args[@]}" ;;
      render:*.xml) check "$regex" "$work" "$render" "$scene" --rtk-geometry "$input" -o @OUT@ "${extra_args[@]}" ;;
      render:*) check "$regex" "$work" "$render" "$input" --views "$views" -o @OUT@ "${extra_args[@]}" ;;
      inspect:*) check "$regex" "$work" "$inspect" "$input" "${extra_args[@]}" ;;
      *) fail "unknown application $app" ;;
    esac
    ;;
  command)
    [ $# -ge 4 ] && [ "$3" = "--" ] || fail "usage: $0 command REGEX WORK_DIR -- COMMAND..."
    regex=$1 work=$2
    shift 3
    check "$regex" "$work" "$@"
    ;;
  *)
    fail "usage: $0 row ... | command ..."
    ;;
esac
