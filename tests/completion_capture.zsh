# zsh -f tests/completion_capture.zsh FPATH_DIR LINE...: completes each LINE in a real
# interactive zsh (under zpty, after compinit) as if Tab were pressed, and prints "<<CASE>>k"
# then "<<HIT>>candidate" for every candidate offered. Run by tests/test_cli_usage.py.
#
# Every step ends with a marker the shell prints once it has done all typed before it (input is
# read in order), and the output is read up to that marker: no guess of how long compinit or a
# completion takes on a busy machine. The marker is typed as '<<DO''NE>>', so the terminal's
# echo of the command line never matches it.
zmodload zsh/zpty
zpty z zsh -f -i
zpty -w z "fpath=($1 \$fpath); autoload -U compinit; compinit -u -d ${TMPDIR:-/tmp}/sar-zcompdump-$$"
zpty -w z 'compadd() { if [[ ${@[1,(i)(-|--)]} == *-(O|A|D)\ * ]]; then builtin compadd "$@"; return $?; fi; typeset -a __hits; builtin compadd -A __hits "$@"; (( $#__hits )) && print -r -l -- "<<HIT>>"${^__hits}; builtin compadd "$@"; }'
until_done() {
  local chunk seen="" deadline=$(( SECONDS + 60 ))
  zpty -w z "print -r -- '<<DO''NE>>'"
  while (( SECONDS < deadline )); do
    if zpty -r -t z chunk; then
      print -rn -- "$chunk"
      seen+=$chunk
      [[ $seen == *'<<DONE>>'* ]] && return 0
    else
      sleep 0.05
    fi
  done
  return 1
}
until_done > /dev/null
k=0
for line in "${@[2,-1]}"; do
  (( k++ ))
  zpty -w z "print -r -- '<<CASE>>'$k"
  zpty -n -w z "$line"$'\t'
  zpty -n -w z $'\C-u'
  until_done
done
zpty -d z
