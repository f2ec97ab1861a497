"""What makes the `sar` parser strict and helpful, on top of argparse.

- A mistyped command, choice or option gets the closest one suggested (``sar resise``: did you
  mean resize?); an option of another command says which commands have it and points at the
  help of the command that was run (``sar analyze x.obj --width 3``).
- Long options are never abbreviated (``--w`` is not taken for ``--width``): a script that works
  today must not change meaning when a command gains an option.
- An option given twice is an error, not "the last one wins" (``--width 2 --width 3``);
  ``-D`` and other repeatable options collect their values as documented.
"""

import argparse
import difflib

#: The namespace attribute that records which options were given (removed after parsing).
GIVEN = "_sar_options_given"


def _once(base):
    """An argparse action class like base that refuses to be given twice."""

    class Once(base):
        def __call__(self, parser, namespace, values, option_string=None):
            if option_string is not None:
                given = namespace.__dict__.setdefault(GIVEN, set())
                if self.dest in given:
                    raise argparse.ArgumentError(self, "given more than once (give it once)")
                given.add(self.dest)
            super().__call__(parser, namespace, values, option_string)

    Once.__name__ = f"{base.__name__.lstrip('_')}Once"
    return Once


_ONCE = {name: _once(base) for name, base in (
    ("store", argparse._StoreAction), ("store_const", argparse._StoreConstAction),
    ("store_true", argparse._StoreTrueAction), ("store_false", argparse._StoreFalseAction))}


def register_once_actions(parser):
    """Make the store actions of parser (and of the parsers made like it) refuse repeats."""
    parser.register("action", None, _ONCE["store"])
    for name, action in _ONCE.items():
        parser.register("action", name, action)


def forget_given(namespace):
    namespace.__dict__.pop(GIVEN, None)


def closest(word, candidates):
    """The candidates word may have meant: those it starts, else the nearest spellings."""
    candidates = list(candidates)
    started = [c for c in candidates if word and c.startswith(word) and c != word]
    if started:
        return started[:3]
    scored = sorted(((difflib.SequenceMatcher(None, word, c).ratio(), c) for c in candidates), reverse=True)
    best = scored[0][0] if scored else 0.0
    # the nearest, and a second only when it is as near (two spellings equally likely)
    return [c for ratio, c in scored[:2] if ratio >= CUTOFF and ratio >= best - TIE]


#: How alike a typo and a name must be to suggest it (difflib's ratio; its own default) and
#: how close a second suggestion must come to the first.
CUTOFF, TIE = 0.6, 0.05


def _either(words):
    return " or ".join(words)


def invalid_choice(action, value):
    """The message for a value outside an action's choices, with the closest suggested."""
    choices = [str(c) for c in action.choices]
    near = closest(str(value), choices)
    hint = f": did you mean {_either(near)}?" if near else ""
    if isinstance(action, argparse._SubParsersAction):
        return f"unknown command {value!r}{hint} (commands: {', '.join(choices)})"
    return f"invalid choice {value!r}{hint} (choose from {', '.join(choices)})"


def subparsers_of(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices
    return {}


def subparser(parser, command):
    """The parser of a subcommand, or None."""
    return subparsers_of(parser).get(command) if command else None


def long_options(parser):
    return [s for action in parser._actions for s in action.option_strings if s.startswith("--")]


def unknown_option(top, parser, command, option):
    """The message for an option the parser of command (or the top parser) does not have."""
    option = option.split("=", 1)[0]
    others = [f"sar {name}" for name, sub in subparsers_of(top).items()
              if name != command and option in sub._option_string_actions]
    if others and command:
        where = _either(others) if len(others) <= 3 else f"{len(others)} other commands"
        return f"{option} is an option of {where}, not of sar {command}"
    near = closest(option, long_options(parser)) if option.startswith("--") else []
    if near:
        return f"unknown option {option}: did you mean {_either(near)}?"
    return f"unknown option {option}"


def unrecognized(top, parser, command, extras):
    """The message for arguments the parser of command (or the top parser) did not take."""
    options = [e for e in extras if e.startswith("-") and e != "-"]
    if not options:
        return f"unexpected argument {extras[0]!r}"
    return unknown_option(top, parser, command, options[0])


def first_unknown_long_option(top, argv):
    """(parser, message) for the first ``--option`` the command run does not have, or None.

    argparse checks required arguments before it looks at the ones it did not take, so
    ``sar resize in.obj --witdh 3`` would only say that -o is missing; the misspelling is the
    real mistake, so it is found first. Values never start with ``--``, so every such token
    before a ``--`` separator is an option.
    """
    commands = subparsers_of(top)
    tokens = iter(argv)
    command = None
    for token in tokens:
        if token == "--":
            return None
        if not token.startswith("-"):
            command = token if token in commands else None
            break
        if token.startswith("--") and token.split("=", 1)[0] not in top._option_string_actions:
            return top, unknown_option(top, top, None, token)
    if command is None:
        return None
    parser = commands[command]
    for token in tokens:
        if token == "--":
            return None
        if token.startswith("--") and token.split("=", 1)[0] not in parser._option_string_actions:
            return parser, unknown_option(top, parser, command, token)
    return None
