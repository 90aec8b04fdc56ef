# shellcheck shell=bash
# The batch description shared by scripts/render-all.sh and scripts/farm-submit.sh (sourced,
# not run): the list of scenes with their render options, the NAME of each scene's output
# folder, and the check that no two scenes share one.
#
# A batch file (--batch FILE; e.g. scenes/batches/small.batch) is a text file of lines:
#   # a comment (a line whose first word starts with #; a word starting with # ends a line)
#   options: --width 640 --height 360      render options for the scenes listed after it
#   ../bird.yaml --frames 0:99 --samples 2 a scene, then its own render options
# Words are separated by blanks (no quoting: no blanks in paths or values). A scene's path is
# relative to the batch file's folder (or absolute). An "options:" line replaces the one
# before it, from the next scene on. A scene's options are, in this order of precedence
# (later wins, option by option): the file's "options:", the scene's own, then the options
# after "--" on the command line. Options merge by name: "--width 32" replaces "--width 640";
# a word that starts with "-" is an option, the word after it its value unless that also
# starts with "-" (so a value may not start with "-"); -o/--output, -q/--quiet are one each;
# --assets DIR is repeatable: every one is kept.
#
# NAME: the scene file's name without .yaml, prefixed with its folder's name and "_"
# ("bird_calm" for scenes/bird/calm.yaml) unless the folder is called scenes, or the scene is
# given as a bare file name. "./" and "x/.." in the path are resolved first.
#
# The sourcing script defines usage MESSAGE (print it, exit 2). It gets:
#   batch_add SCENE [OPTIONS...]   one scene, as given on the command line
#   batch_read FILE                every scene of a batch file
#   batch_names OUT                fills BATCH_NAMES; usage() if two scenes share OUT/NAME
#   batch_options K [EXTRA...]     scene K's options merged with EXTRA, in the array
#                                  BATCH_OPTS; EXTRA alone, unmerged, when the scene
#                                  has none of its own (so plain usage passes them as given)
#   batch_guidesim TOOL REPO HINT  the guidesim both run: $GUIDESIM, else guidesim on PATH,
#                                  else REPO/build/app/guidesim; sets BIN (absolute when it had a
#                                  "/") and FROM (which rule), prints "TOOL: using BIN (FROM)";
#                                  exit 1 with "no guidesim: put it on PATH, set
#                                  GUIDESIM=/path/to/guidesim" HINT when there is none
# and BATCH_SCENES (the scene paths: as given, or for a batch file's, joined to its folder).

batch_guidesim() {
  local tool=$1 repo=$2 hint=$3
  if [ -n "${GUIDESIM:-}" ]; then
    BIN=$GUIDESIM
    FROM="from \$GUIDESIM"
  elif BIN=$(command -v guidesim); then
    FROM="from PATH"
  elif [ -x "$repo/build/app/guidesim" ]; then
    BIN=$repo/build/app/guidesim
    FROM="the repository's build/"
  else
    echo "$tool: no guidesim: put it on PATH, set GUIDESIM=/path/to/guidesim$hint" >&2
    exit 1
  fi
  case "$BIN" in /*) ;; */*) BIN=$PWD/$BIN ;; esac  # relative to the caller, like the scenes
  [ -x "$BIN" ] || { echo "$tool: '$BIN' ($FROM) is not an executable file" >&2; exit 1; }
  echo "$tool: using $BIN ($FROM)"
}

BATCH_SCENES=()
BATCH_NAMES=()
BATCH_OPTS=()
_BATCH_SCENE_OPTS=()  # per scene: its options joined with the unit separator \x1f
_BATCH_US=$'\x1f'

# Lexical normalisation: drops "." and empty components and folds "x/.."; keeps a leading "/"
# and leading ".." components.
batch_normalise() {
  local path=$1 part out=() abs=""
  [ "${path#/}" != "$path" ] && abs=/
  local IFS=/
  for part in $path; do
    case "$part" in
      ''|.) ;;
      ..) if [ ${#out[@]} -gt 0 ] && [ "${out[-1]}" != .. ]; then unset 'out[-1]'
          elif [ -z "$abs" ]; then out+=(..); fi ;;
      *) out+=("$part") ;;
    esac
  done
  local joined="${out[*]}"
  if [ -n "$abs" ]; then echo "/$joined"; else echo "${joined:-.}"; fi
}

# The NAME of a scene's output folder (see above).
batch_name() {
  local path name dir parent
  path=$(batch_normalise "$1")
  name=$(basename "$path" .yaml)
  case "$path" in */*) ;; *) echo "$name"; return ;; esac
  dir=$(dirname "$path")
  parent=$(basename "$dir")
  if [ "$parent" = .. ]; then  # "../a.yaml": the folder's real name
    parent=$(cd "$dir" 2>/dev/null && basename "$(pwd)") || parent=..
  fi
  if [ "$parent" != scenes ] && [ "$parent" != . ] && [ "$parent" != / ] && [ "$parent" != .. ]; then
    name="${parent}_$name"
  fi
  echo "$name"
}

batch_add() {
  local scene=$1; shift
  BATCH_SCENES+=("$scene")
  _BATCH_SCENE_OPTS+=("$(_batch_join "$@")")
}

# Joins words with the unit separator; _batch_split undoes it into the array named by $1.
_batch_join() { local IFS=$_BATCH_US; echo "$*"; }
_batch_split() { IFS=$_BATCH_US read -ra "$1" <<<"$2"; }

batch_read() {
  local file=$1 dir line words lineno=0 common=() k scene
  [ -f "$file" ] && [ -r "$file" ] || usage "--batch: cannot read '$file'"
  dir=$(dirname "$file")
  while IFS= read -r line || [ -n "$line" ]; do
    lineno=$((lineno + 1))
    read -ra words <<<"$line"
    # A word starting with # ends the line.
    for k in "${!words[@]}"; do
      if [ "${words[$k]#\#}" != "${words[$k]}" ]; then words=("${words[@]:0:$k}"); break; fi
    done
    [ ${#words[@]} -eq 0 ] && continue
    if [ "${words[0]}" = options: ]; then
      common=("${words[@]:1}")
      _batch_check_words "$file:$lineno" "${common[@]}"
      continue
    fi
    case "${words[0]}" in
      -*) usage "$file:$lineno: expected a scene or 'options:', got '${words[0]}'" ;;
    esac
    scene=${words[0]}
    case "$scene" in /*) ;; *) scene=$(batch_normalise "$dir/$scene") ;; esac
    [ -f "$scene" ] || usage "$file:$lineno: no scene file '$scene'"
    _batch_check_words "$file:$lineno" "${words[@]:1}"
    _batch_merge "${common[@]}" "$_BATCH_US" "${words[@]:1}"
    batch_add "$scene" "${BATCH_OPTS[@]}"
  done <"$file"
  BATCH_OPTS=()
}

# Every word is an option or an option's value.
_batch_check_words() {
  local where=$1 prev="" w; shift
  for w in "$@"; do
    case "$w" in
      -*) prev=$w ;;
      *) [ -n "$prev" ] || usage "$where: '$w' is not an option (options start with -)"
         prev="" ;;
    esac
  done
}

# The name an option is merged by.
_batch_key() {
  case "$1" in
    -o) echo --output ;;
    -q) echo --quiet ;;
    --*=*) echo "${1%%=*}" ;;
    *) echo "$1" ;;
  esac
}

# Merges option lists (separated by a unit separator word; later wins, option by option) into
# BATCH_OPTS, in the order each option first appears.
_batch_merge() {
  local args=("$@") keys=() vals=() n=$# i=0 j found w key val parts
  while [ $i -lt $n ]; do
    w=${args[$i]}
    i=$((i + 1))
    [ "$w" = "$_BATCH_US" ] && continue
    key=$(_batch_key "$w")
    val=("$w")
    if [ "${w#--*=}" = "$w" ] && [ $i -lt $n ] && [ "${args[$i]}" != "$_BATCH_US" ] &&
       [ "${args[$i]#-}" = "${args[$i]}" ]; then
      val+=("${args[$i]}")
      i=$((i + 1))
    fi
    found=-1
    [ "$key" = --assets ] && key="--assets $i"  # repeatable: each one is kept
    for j in "${!keys[@]}"; do [ "${keys[$j]}" = "$key" ] && found=$j; done
    if [ $found -ge 0 ]; then
      vals[$found]=$(_batch_join "${val[@]}")
    else
      keys+=("$key")
      vals+=("$(_batch_join "${val[@]}")")
    fi
  done
  BATCH_OPTS=()
  for val in "${vals[@]}"; do
    _batch_split parts "$val"
    BATCH_OPTS+=("${parts[@]}")
  done
}

batch_options() {
  local k=$1 own; shift
  _batch_split own "${_BATCH_SCENE_OPTS[$k]}"
  if [ ${#own[@]} -eq 0 ]; then
    BATCH_OPTS=("$@")
  else
    _batch_merge "${own[@]}" "$_BATCH_US" "$@"
  fi
}

batch_names() {
  local root=$1 k scene name
  declare -A seen=()
  BATCH_NAMES=()
  for k in "${!BATCH_SCENES[@]}"; do
    scene=${BATCH_SCENES[$k]}
    name=$(batch_name "$scene")
    if [ -n "${seen[$name]:-}" ]; then
      usage "'${seen[$name]}' and '$scene' would both render into $root/$name"
    fi
    seen[$name]=$scene
    BATCH_NAMES+=("$name")
  done
}
