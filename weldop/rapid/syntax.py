"""A parser of the RAPID program modules weldop writes (and modules like them):
module, data declarations with aggregate values, PROCs and FUNCs with parameters
and an ERROR handler, and statements (procedure calls with positional, optional
``\\Name:=`` and switch ``\\Name`` arguments; assignments; IF/ELSE; RETURN) whose
values are expressions (operators, function calls, record fields such as
``j.robax.rax_1``). Used by ``weldop diff`` and the tests' checker. Anything outside
that subset (FOR, WHILE, TEST, GOTO, ...) is a ``RapidSyntaxError`` with its line number.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_TOKEN = re.compile(
    r"""(?P<ws>[ \t\r]+)|(?P<nl>\n)|(?P<comment>![^\n]*)|(?P<string>"(?:[^"\\\n]|""|\\.)*")
    |(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)
    |(?P<op>:=|<>|<=|>=|[\\,;\[\](){}+\-*/<>=:.])""",
    re.VERBOSE,
)


class RapidSyntaxError(Exception):
    def __init__(self, line: int, message: str) -> None:
        self.line = line
        super().__init__(f"line {line}: {message}")


@dataclass(frozen=True)
class Token:
    kind: str
    text: str
    line: int


@dataclass(frozen=True)
class Ref:
    """A name used as a value."""

    name: str
    line: int


@dataclass(frozen=True)
class DataDecl:
    storage: str  # CONST | VAR | PERS
    type: str
    name: str
    dims: tuple[int, ...]
    value: object  # None, float, str, bool, Ref or list of those
    line: int
    local: bool = False
    task: bool = False  # TASK PERS: one value per task, not shared between the tasks


@dataclass(frozen=True)
class Arg:
    name: str | None  # None: positional; else optional argument name
    value: object  # None for a switch
    line: int


@dataclass(frozen=True)
class Call:
    routine: str
    args: tuple[Arg, ...]
    line: int


@dataclass(frozen=True)
class Assign:
    target: str
    value: object
    line: int


@dataclass(frozen=True)
class Field:
    """A record component used as a value: ``base.path[0].path[1]``."""

    base: Ref
    path: tuple[str, ...]


@dataclass(frozen=True)
class Expr:
    """An operator on operands ("+", "=", "AND", "NOT", "neg", ...) or, with op "call",
    the function ``name`` applied to ``args``."""

    op: str
    args: tuple
    line: int
    name: str = ""


@dataclass
class If:
    cond: object
    then: list
    otherwise: list
    line: int


@dataclass(frozen=True)
class Return:
    value: object  # None: RETURN from a PROC
    line: int


@dataclass(frozen=True)
class Param:
    type: str
    name: str
    mode: str  # "" | VAR | PERS | INOUT


@dataclass
class Routine:
    name: str
    params: list[Param]
    data: list[DataDecl] = field(default_factory=list)
    body: list = field(default_factory=list)
    line: int = 0
    returns: str = ""  # a FUNC's data type; "" for a PROC
    error: list = field(default_factory=list)  # the ERROR handler's statements


def statements(body: list):
    """Every statement of ``body``, the branches of IFs included, in program order."""
    for st in body:
        yield st
        if isinstance(st, If):
            yield from statements(st.then)
            yield from statements(st.otherwise)


def names_in(value) -> list[Ref]:
    """Every name an expression reads (function names excluded)."""
    if isinstance(value, Ref):
        return [value]
    if isinstance(value, Field):
        return [value.base]
    if isinstance(value, Expr):
        return [r for a in value.args for r in names_in(a)]
    if isinstance(value, list):
        return [r for v in value for r in names_in(v)]
    return []


@dataclass
class Module:
    name: str
    data: list[DataDecl] = field(default_factory=list)
    routines: list[Routine] = field(default_factory=list)
    comments: list[str] = field(default_factory=list)

    def routine(self, name: str) -> Routine | None:
        return next((r for r in self.routines if r.name.lower() == name.lower()), None)


def tokenize(text: str) -> tuple[list[Token], list[str]]:
    tokens, comments = [], []
    line, pos = 1, 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise RapidSyntaxError(line, f"unexpected character {text[pos]!r}")
        kind = m.lastgroup
        if kind == "nl":
            line += 1
        elif kind == "comment":
            comments.append(m.group())
        elif kind != "ws":
            tokens.append(Token(kind, m.group(), line))
        pos = m.end()
    tokens.append(Token("eof", "", line))
    return tokens, comments


class _Parser:
    def __init__(self, tokens: list[Token]) -> None:
        self.t = tokens
        self.i = 0

    @property
    def tok(self) -> Token:
        return self.t[self.i]

    def is_kw(self, *words: str) -> bool:
        return self.tok.kind == "ident" and self.tok.text.upper() in words

    def take(self) -> Token:
        tok = self.t[self.i]
        self.i += 1
        return tok

    def expect(self, text: str) -> Token:
        tok = self.take()
        if tok.text.upper() != text.upper():
            raise RapidSyntaxError(tok.line, f"expected {text!r}, got {tok.text or 'end of file'!r}")
        return tok

    def ident(self) -> Token:
        tok = self.take()
        if tok.kind != "ident":
            raise RapidSyntaxError(tok.line, f"expected a name, got {tok.text or 'end of file'!r}")
        return tok

    def module(self) -> Module:
        self.expect("MODULE")
        mod = Module(self.ident().text)
        if self.tok.text == "(":  # module attributes such as (SYSMODULE, NOSTEPIN)
            while self.take().text != ")":
                if self.tok.kind == "eof":
                    raise RapidSyntaxError(self.tok.line, "unclosed module attributes")
        while not self.is_kw("ENDMODULE"):
            if self.tok.kind == "eof":
                raise RapidSyntaxError(self.tok.line, "missing ENDMODULE")
            local = task = False
            if self.is_kw("LOCAL", "TASK"):
                scope = self.take().text.upper()
                local, task = scope == "LOCAL", scope == "TASK"
            if self.is_kw("CONST", "VAR", "PERS"):
                if mod.routines:
                    raise RapidSyntaxError(self.tok.line, "data declaration after a routine")
                mod.data.append(self.declaration(local, task))
            elif self.is_kw("PROC", "FUNC"):
                mod.routines.append(self.proc())
            else:
                raise RapidSyntaxError(self.tok.line, f"expected a declaration, PROC or FUNC, got {self.tok.text!r}")
        self.take()
        if self.tok.kind != "eof":
            raise RapidSyntaxError(self.tok.line, "text after ENDMODULE")
        return mod

    def declaration(self, local: bool = False, task: bool = False) -> DataDecl:
        storage = self.take()
        dtype = self.ident().text
        name = self.ident()
        dims: list[int] = []
        if self.tok.text == "{":
            self.take()
            while True:
                n = self.take()
                if n.kind != "number" or not n.text.isdigit():
                    raise RapidSyntaxError(n.line, "expected an integer array size")
                dims.append(int(n.text))
                if self.tok.text == ",":
                    self.take()
                    continue
                self.expect("}")
                break
        value = None
        if self.tok.text == ":=":
            self.take()
            value = self.value()
        elif storage.text.upper() == "CONST":
            raise RapidSyntaxError(name.line, f"CONST {name.text} needs a value")
        self.expect(";")
        return DataDecl(storage.text.upper(), dtype, name.text, tuple(dims), value, name.line, local, task)

    def value(self):
        tok = self.tok
        if tok.text == "[":
            self.take()
            items = []
            if self.tok.text != "]":
                while True:
                    items.append(self.value())
                    if self.tok.text == ",":
                        self.take()
                        continue
                    break
            self.expect("]")
            return items
        if tok.text in ("-", "+"):
            self.take()
            num = self.take()
            if num.kind != "number":
                raise RapidSyntaxError(num.line, "expected a number after the sign")
            return -float(num.text) if tok.text == "-" else float(num.text)
        self.take()
        if tok.kind == "number":
            return float(tok.text)
        if tok.kind == "string":
            return tok.text[1:-1]
        if tok.kind == "ident":
            if tok.text.upper() in ("TRUE", "FALSE"):
                return tok.text.upper() == "TRUE"
            return Ref(tok.text, tok.line)
        raise RapidSyntaxError(tok.line, f"expected a value, got {tok.text or 'end of file'!r}")

    def proc(self) -> Routine:
        kind = self.take().text.upper()
        returns = self.ident().text if kind == "FUNC" else ""
        name = self.ident()
        self.expect("(")
        params: list[Param] = []
        while self.tok.text != ")":
            mode = ""
            if self.is_kw("VAR", "PERS", "INOUT"):
                mode = self.take().text.upper()
            ptype = self.ident().text
            params.append(Param(ptype, self.ident().text, mode))
            if self.tok.text == ",":
                self.take()
            elif self.tok.text != ")":
                raise RapidSyntaxError(self.tok.line, "expected ',' or ')' in the parameter list")
        self.take()
        routine = Routine(name.text, params, line=name.line, returns=returns)
        while self.is_kw("CONST", "VAR", "PERS"):
            routine.data.append(self.declaration())
        end = "END" + kind
        routine.body = self.block(end, "ERROR")
        if self.is_kw("ERROR"):
            self.take()
            routine.error = self.block(end)
        self.expect(end)
        return routine

    def block(self, *ends: str) -> list:
        """Statements up to (not including) one of the keywords ``ends``."""
        body = []
        while not self.is_kw(*ends):
            if self.tok.kind == "eof":
                raise RapidSyntaxError(self.tok.line, f"missing {ends[0]}")
            body.append(self.statement())
        return body

    def statement(self):
        head = self.ident()
        word = head.text.upper()
        if word in ("FOR", "WHILE", "TEST", "GOTO", "RAISE", "ELSEIF"):
            raise RapidSyntaxError(head.line, f"{head.text} is outside the parsed subset")
        if word == "IF":
            cond = self.expr()
            self.expect("THEN")
            then = self.block("ELSE", "ENDIF")
            otherwise = []
            if self.is_kw("ELSE"):
                self.take()
                otherwise = self.block("ENDIF")
            self.expect("ENDIF")
            return If(cond, then, otherwise, head.line)
        if word == "RETURN":
            value = None if self.tok.text == ";" else self.expr()
            self.expect(";")
            return Return(value, head.line)
        target = head.text
        while self.tok.text == ".":
            self.take()
            target += "." + self.ident().text
        if self.tok.text == ":=":
            self.take()
            value = self.expr()
            self.expect(";")
            return Assign(target, value, head.line)
        if target != head.text:
            raise RapidSyntaxError(head.line, f"expected ':=' after {target}")
        args: list[Arg] = []
        while self.tok.text != ";":
            if self.tok.kind == "eof":
                raise RapidSyntaxError(head.line, f"missing ';' after {head.text}")
            if self.tok.text == "\\":
                self.take()
                opt = self.ident()
                if self.tok.text == ":=":
                    self.take()
                    args.append(Arg(opt.text, self.expr(), opt.line))
                else:
                    args.append(Arg(opt.text, None, opt.line))
            else:
                args.append(Arg(None, self.expr(), self.tok.line))
                if self.tok.text not in (",", ";", "\\"):
                    raise RapidSyntaxError(self.tok.line, f"expected ',' or ';' after an argument of {head.text}")
            if self.tok.text == ",":
                self.take()
                if self.tok.text == ";":
                    raise RapidSyntaxError(self.tok.line, "missing argument after ','")
        self.take()
        return Call(head.text, tuple(args), head.line)


    # expressions, lowest precedence first; literals and names come back as value() gives them
    def expr(self):
        return self._binary(("OR", "XOR"), self._and)

    def _and(self):
        return self._binary(("AND",), self._not)

    def _not(self):
        if self.is_kw("NOT"):
            line = self.take().line
            return Expr("NOT", (self._not(),), line)
        return self._binary(("=", "<>", "<", ">", "<=", ">="), self._sum, once=True)

    def _sum(self):
        return self._binary(("+", "-"), self._product)

    def _product(self):
        return self._binary(("*", "/", "DIV", "MOD"), self._unary)

    def _binary(self, ops: tuple[str, ...], operand, once: bool = False):
        left = operand()
        while self.tok.text.upper() in ops and self.tok.kind in ("op", "ident"):
            tok = self.take()
            left = Expr(tok.text.upper(), (left, operand()), tok.line)
            if once:
                break
        return left

    def _unary(self):
        tok = self.tok
        if tok.text in ("-", "+"):
            self.take()
            value = self._unary()
            if isinstance(value, float):
                return -value if tok.text == "-" else value
            return Expr("neg", (value,), tok.line) if tok.text == "-" else value
        if tok.text == "(":
            self.take()
            value = self.expr()
            self.expect(")")
            return value
        if tok.kind == "ident" and tok.text.upper() not in ("TRUE", "FALSE") and self.t[self.i + 1].text in ("(", "."):
            self.take()
            if self.tok.text == "(":
                self.take()
                args = []
                while self.tok.text != ")":
                    args.append(self.expr())
                    if self.tok.text == ",":
                        self.take()
                    elif self.tok.text != ")":
                        raise RapidSyntaxError(self.tok.line, f"expected ',' or ')' in the call of {tok.text}")
                self.take()
                return Expr("call", tuple(args), tok.line, tok.text)
            path = []
            while self.tok.text == ".":
                self.take()
                path.append(self.ident().text)
            return Field(Ref(tok.text, tok.line), tuple(path))
        return self.value()


def parse_module(text: str) -> Module:
    tokens, comments = tokenize(text)
    mod = _Parser(tokens).module()
    mod.comments = comments
    return mod
