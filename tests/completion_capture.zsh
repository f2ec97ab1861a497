# zsh -f tests/completion_capture.zsh FPATH_DIR LINE...: completes each LINE in a real
# interactive zsh (under zpty, after compinit) as if Tab were pressed, and prints "<<CASE>>k"
# then "<<HIT>>candidate" for every candidate offered. Run by tests/test_cli_usage.py.
zmodload zsh/zpty
zpty z zsh -f -i
zpty -w z "fpath=($1 \$fpath); autoload -U compinit; compinit -u -d ${TMPDIR:-/tmp}/sar-zcompdump-$$"
zpty -w z 'compadd() { if [[ ${@[1,(i)(-|--)]} == *-(O|A|D)\ * ]]; then builtin compadd "$@"; return $?; fi; typeset -a __hits; builtin compadd -A __hits "$@"; (( $#__hits )) && print -r -l -- "<<HIT>>"${^__hits}; builtin compadd "$@"; }'
drain() { local chunk quiet=0; while (( quiet < 8 )); do if zpty -r -t z chunk; then print -rn -- "$chunk"; quiet=0; else sleep 0.05; (( quiet++ )); fi; done; }
drain > /dev/null
k=0
for line in "${@[2,-1]}"; do
  (( k++ ))
  zpty -w z "print -r -- '<<CASE>>'$k"
  zpty -n -w z "$line"$'\t'
  drain
  zpty -n -w z $'\C-u'
done
zpty -d z
