#!/usr/bin/python3
"""No C++ function outside test/ is longer than 60 lines (issue 25: long functions are split into
named steps, and stay split).

What is a function: every brace block that is the body of a function, a constructor (with its
member initialisers), an operator or a lambda. Only the outermost ones count, so a lambda (or a
local class's method) counts within the function that holds it; a lambda outside any function
(a namespace-scope initialiser) counts on its own.

How long: from the line where the declaration opens (its first token after the previous `;`,
`{`, `}` or access specifier: a template header, attributes, the return type) to the line of
the body's closing brace, both included; blank and comment lines inside count, as a reader
scrolls through them.

How it reads C++: comments, string and character literals (raw strings R"x(...)x" too, with
any prefix) and preprocessor lines are blanked first, newlines kept, so that no brace or
parenthesis inside them counts; a ' between digits is a digit separator, not a character
literal. Then each `{` is classified by what precedes it: `) {` after a name that is not
a keyword (if, for, while, switch, catch, ...), with any qualifiers (const, noexcept(...),
override, -> trailing return type, ...) in between, is a function; `] {` and `](...) {` are
lambdas; a constructor's `: a_(x), b_{y} {` is walked back to its parameter list.

  check-function-length.py [--max N] [PATH...]   exit 0: none too long; 1: listed; 2: error
PATH is a file or a folder (default: the repository); in a folder, .cpp, .hpp, .h and .cc
files are read, except under test/ (the repository's), build*/ and hidden folders.
"""
import argparse
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
# A name before `(...) {` that is one of these starts a statement or an expression, not a body.
NOT_FUNCTIONS = {"if", "for", "while", "switch", "catch", "return", "sizeof", "alignof",
                 "decltype", "noexcept", "throw", "static_assert", "alignas", "else", "do",
                 "case", "new", "delete", "co_return", "co_await", "typeid"}
# What may stand between a parameter list's `)` and the body's `{`.
QUALIFIERS = {"const", "volatile", "noexcept", "override", "final", "mutable", "constexpr",
              "try", "&", "&&"}
RAW_PREFIX = re.compile(r"(?:u8|u|U|L)?R")
TOKEN = re.compile(r"""[A-Za-z_][A-Za-z0-9_]*|[0-9][0-9A-Za-z_.']*|::|->|&&|\.\.\.|"[^"]*"|\S""")


def blank(text):
    """text with comments, literals' contents and preprocessor lines turned into spaces
    (newlines kept, a literal keeps its two quotes), so that only code is left to scan."""
    out = []
    i, n = 0, len(text)
    line_start = True  # only whitespace since the last newline: a '#' starts a directive
    while i < n:
        c = text[i]
        end = None
        if line_start and c == "#":
            end = directive_end(text, i)
        elif text.startswith("//", i):
            end = directive_end(text, i)  # a line comment ends where a directive does
        elif text.startswith("/*", i):
            close = text.find("*/", i + 2)
            end = n if close < 0 else close + 2
        elif c in "\"'" and not digit_separator(text, i):
            end = raw_string_end(text, i) if raw_prefix(text, i) else quoted_end(text, i)
            closed = end - i >= 2 and text[end - 1] == c
            out.append(c + spaces(text[i + 1:end - 1]) + c if closed else spaces(text[i:end]))
            i, line_start = end, False
            continue
        if end is not None:
            out.append(spaces(text[i:end]))
            i = end
            continue
        out.append(c)
        if c == "\n":
            line_start = True
        elif not c.isspace():
            line_start = False
        i += 1
    return "".join(out)


def spaces(s):
    return re.sub(r"[^\n]", " ", s)


def raw_prefix(text, i):
    """Whether the " at i opens a raw string: the name just before it is R, u8R, uR, UR or LR."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] == "_"):
        j -= 1
    return text[i] == '"' and RAW_PREFIX.fullmatch(text[j:i]) is not None


def directive_end(text, i):
    """Where a preprocessor line (or a // comment) that starts at i ends: at the first newline
    not escaped by a backslash."""
    while True:
        nl = text.find("\n", i)
        if nl < 0:
            return len(text)
        if text[nl - 1] != "\\" and not (text[nl - 1] == "\r" and text[nl - 2] == "\\"):
            return nl
        i = nl + 1


def quoted_end(text, i):
    """The index after the closing quote of the "..." or '...' literal that opens at i."""
    quote, j = text[i], i + 1
    while j < len(text) and text[j] != quote and text[j] != "\n":
        j += 2 if text[j] == "\\" else 1
    return min(j + 1, len(text))


def raw_string_end(text, i):
    """The index after R"delim( ... )delim" that opens (its quote) at i."""
    paren = text.find("(", i)
    close = -1 if paren < 0 else text.find(")" + text[i + 1:paren] + '"', paren)
    return len(text) if close < 0 else close + paren - i + 1


def digit_separator(text, i):
    """Whether the ' at i is inside a number (1'000'000, 0xFF'FF), not a character literal."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_.'"):
        j -= 1
    return j < i and text[j].isdigit()


class Tokens:
    """The code's tokens with their lines and, for each bracket, the index of its partner."""

    def __init__(self, code):
        self.text, self.line = [], []
        for number, line in enumerate(code.split("\n"), start=1):
            for t in TOKEN.findall(line):
                self.text.append(t)
                self.line.append(number)
        self.partner = {}
        self.unbalanced = None
        stack = []
        pairs = {")": "(", "]": "[", "}": "{"}
        for k, t in enumerate(self.text):
            if t in "([{":
                stack.append(k)
            elif t in pairs:
                if not stack or self.text[stack[-1]] != pairs[t]:
                    self.unbalanced = self.unbalanced or self.line[k]
                    continue
                opened = stack.pop()
                self.partner[opened], self.partner[k] = k, opened
        if stack and self.unbalanced is None:
            self.unbalanced = self.line[stack[-1]]

    def at(self, k):
        return self.text[k] if 0 <= k < len(self.text) else ""


def skip_qualifiers(tok, j):
    """From the token before a body's `{`, back over what may follow a parameter list:
    const, noexcept(...), override, attributes, a trailing return type. The index of `)`."""
    while j >= 0:
        t = tok.at(j)
        if t in QUALIFIERS:
            j -= 1
        elif t == ")" and tok.at(tok.partner.get(j, 0) - 1) in ("noexcept", "throw"):
            j = tok.partner[j] - 2
        elif t == "]" and tok.at(j - 1) == "]":  # [[nodiscard]] and the like
            j = tok.partner.get(tok.partner.get(j, -1) + 1, j) - 2
        else:
            arrow = trailing_return_arrow(tok, j)
            if arrow is None:
                return j
            j = arrow - 1
    return j


def trailing_return_arrow(tok, j):
    """If tokens ..j end a trailing return type `-> T`, the index of `->`."""
    while j >= 0:
        t = tok.at(j)
        if t == "->":
            return j
        if t == ")" and tok.at(tok.partner.get(j, 0) - 1) == "decltype":
            j = tok.partner[j] - 2
        elif re.match(r"[A-Za-z_]", t) or t in ("::", "<", ">", ",", "*", "&", "&&"):
            j -= 1
        else:
            return None
    return None


def lambda_introducer(tok, close):
    """Whether the ] at close ends a lambda's captures, not a subscript or an array's size."""
    if close not in tok.partner:
        return False
    before = tok.at(tok.partner[close] - 1)
    return before == "return" or not re.match(r"[A-Za-z0-9_)\]]", before)


def lambda_name(tok, opened):
    """`name = []` for a lambda assigned to a name, else `[]`."""
    if tok.at(opened - 1) == "=" and re.match(r"[A-Za-z_]", tok.at(opened - 2)):
        return tok.at(opened - 2) + " = []"
    return "[]"


def name_before(tok, k):
    """The (qualified) name that ends at token k, and the index of its first token.
    Handles A::B::f, ~A, operator==, operator(), operator bool, f<T>."""
    for back in range(1, 4):  # operator==, operator(), operator new[]
        if tok.at(k - back) == "operator":
            first, symbol = qualified(tok, k - back), "".join(tok.text[k - back + 1:k + 1])
            space = " " if re.match(r"[A-Za-z_]", symbol) else ""  # operator bool
            return "".join(tok.text[first:k - back + 1]) + space + symbol, first
    if tok.at(k) == ">":
        depth, j = 0, k
        while j >= 0:
            depth += {">": 1, "<": -1}.get(tok.at(j), 0)
            if depth == 0:
                break
            j -= 1
        k = j - 1
    if not re.match(r"[A-Za-z_~]", tok.at(k)):
        return None, k
    first = k - 1 if tok.at(k - 1) == "~" else k
    first = qualified(tok, first)
    return "".join(tok.text[first:k + 1]), first


def qualified(tok, k):
    """The first token of the qualified name whose last part starts at k (A::B:: before it)."""
    while tok.at(k - 1) == "::" and re.match(r"[A-Za-z_>]", tok.at(k - 2)):
        k -= 2
        if tok.at(k) == ">":
            depth = 0
            while k >= 0:
                depth += {">": 1, "<": -1}.get(tok.at(k), 0)
                if depth == 0:
                    break
                k -= 1
            k -= 1
    return k


def function_at(tok, brace):
    """For the `{` at index brace: (name, index of the declaration's name) if it opens a
    function's or a lambda's body, else None."""
    j = skip_qualifiers(tok, brace - 1)
    if tok.at(j) == "]" and lambda_introducer(tok, j):
        return lambda_name(tok, tok.partner[j]), tok.partner[j]
    while tok.at(j) in (")", "}") and j in tok.partner:  # a parameter list or an initialiser
        opened = tok.partner[j]
        if tok.at(opened - 1) == "]" and lambda_introducer(tok, opened - 1):
            return lambda_name(tok, tok.partner[opened - 1]), tok.partner[opened - 1]
        name, first = name_before(tok, opened - 1)
        if name is None or name in NOT_FUNCTIONS:
            return None
        before = tok.at(first - 1)
        if before == ",":  # one member initialiser of a constructor: the one before it
            j = first - 2 if tok.at(first - 2) != "..." else first - 3
            continue
        access = tok.at(first - 2) in ("public", "private", "protected")
        if before == ":" and not access:  # the first member initialiser
            j = skip_qualifiers(tok, first - 2)
            if tok.at(j) != ")":
                return None
            continue
        return (name, first) if tok.at(j) == ")" else None
    return None


def declaration_start(tok, k):
    """The first token of the declaration whose name is at k: just after the previous `;`,
    `{`, `}` or `public:` (and the like)."""
    while k > 0:
        t = tok.at(k - 1)
        if t in (";", "{", "}"):
            break
        if t == ":" and tok.at(k - 2) in ("public", "private", "protected"):
            break
        if t in (")", "]") and k - 1 in tok.partner:  # decltype(...), [[attributes]]
            k = tok.partner[k - 1]
            continue
        k -= 1
    return k


def scope_names(tok, body):
    """Named namespaces and classes that enclose the `{` at index body, outermost first."""
    names = []
    for opened, closed in tok.partner.items():
        if tok.at(opened) != "{" or not opened < body < closed:
            continue
        name = scope_name(tok.text[declaration_start(tok, opened):opened])
        if name:
            names.append((opened, name))
    return [n for _, n in sorted(names)]


def scope_name(head):
    """The name that a namespace or class head (the tokens before its `{`) declares, if any:
    the words after namespace, class, struct or union outside a template's <...>, up to the
    base classes."""
    depth = 0
    for i, t in enumerate(head):
        depth += {"<": 1, ">": -1}.get(t, 0)
        if depth == 0 and t in ("namespace", "class", "struct", "union"):
            words = []
            for w in head[i + 1:]:
                if w in (":", "final") or not (re.match(r"[A-Za-z_]", w) or w == "::"):
                    break
                words.append(w)
            return "".join(words)
    return ""


def long_functions(path, limit):
    """(line, name, lines) of each outermost function in path longer than limit lines."""
    tok = Tokens(blank(path.read_text(encoding="utf-8", errors="replace")))
    if tok.unbalanced is not None:
        raise ValueError(f"{path}:{tok.unbalanced}: unbalanced brackets (a preprocessor "
                         "branch opens what another closes?); cannot measure its functions")
    bodies, inside_until = [], -1  # (first token of the declaration, its `{`, name)
    for k, t in enumerate(tok.text):
        if t != "{" or k < inside_until:
            continue
        hit = function_at(tok, k)
        if hit is not None:
            inside_until = tok.partner[k]
            bodies.append((declaration_start(tok, hit[1]), k, hit[0]))
    found = []
    for start, brace, name in bodies:
        # a lambda among a constructor's member initialisers is inside that constructor
        if any(s <= start and brace < b for s, b, _ in bodies):
            continue
        length = tok.line[tok.partner[brace]] - tok.line[start] + 1
        if length > limit:
            scopes = [s for s in scope_names(tok, brace) if not name.startswith(s + "::")]
            found.append((tok.line[start], "::".join(scopes + [name]), length))
    return found


def sources(paths):
    for given in paths:
        if given.is_file():
            yield given
            continue
        for folder, dirs, files in os.walk(given):
            here = Path(folder)
            dirs[:] = sorted(d for d in dirs if not (d.startswith(".") or d.startswith("build")
                                                    or (here / d) == ROOT / "test"))
            yield from (here / f for f in sorted(files) if Path(f).suffix in SUFFIXES)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max", type=int, default=60, help="longest allowed, in lines")
    parser.add_argument("paths", nargs="*", type=Path, default=[ROOT])
    args = parser.parse_args()
    too_long, read = 0, 0
    for path in sources(args.paths):
        read += 1
        try:
            found = long_functions(path, args.max)
        except (OSError, ValueError) as e:
            print(f"check-function-length: {e}", file=sys.stderr)
            sys.exit(2)
        shown = os.path.relpath(path, ROOT) if path.is_relative_to(ROOT) else path
        for line, name, length in found:
            print(f"{shown}:{line}: {name} ({length} line{'' if length == 1 else 's'})")
        too_long += len(found)
    print(f"check-function-length: {read} files, {too_long} functions longer than "
          f"{args.max} lines" + ("" if too_long else ": none"))
    sys.exit(1 if too_long else 0)


if __name__ == "__main__":
    main()
