"""Formulas from scene files, such as ``z = "exp(-x*x - y*y)"``, as numpy functions.

A scene file is data: nothing in it may run as Python. This module therefore
never hands a formula to :func:`eval`, :func:`exec` or a code object. The text
is parsed with :func:`ast.parse` (which only builds a syntax tree), every node
of the tree is checked against a short whitelist, and the checked tree is
evaluated by walking it here, one numpy ufunc per node. Anything outside the
whitelist (attribute access, indexing, strings, keyword arguments, names that
are not a variable, parameter, constant or listed function, ...) raises one
:class:`~svgfacets.validate.SceneError` line naming the key and what is
allowed.

Why not ``eval`` with empty globals? Because that is not a sandbox: escapes
such as ``().__class__.__bases__[0].__subclasses__()`` reach arbitrary classes
without any builtin, and a literal like ``10**10**10`` hangs the interpreter
doing exact integer arithmetic. Walking a whitelisted tree closes both: there
is no attribute access or indexing to walk, and every literal is evaluated as
a ``float64`` (``10**10**10`` is ``inf`` at once, which
:func:`evaluate_finite` then reports).

The whitelist
-------------
* numbers: ``int`` and ``float`` literals (not complex, ``True``/``False``,
  strings or bytes), each finite as a ``float64``;
* the variable names given (``x``, ``y``, ...), the parameter names given and
  the constants ``pi`` and ``e``;
* ``+ - * / **`` and unary ``-`` / ``+``; parentheses;
* calls by bare name, with positional arguments only, of ``exp, sin, cos,
  tan, sqrt, log, abs`` (one argument) and ``arctan2, hypot, minimum,
  maximum`` (two arguments): numpy's functions of the same names.

Limits: at most 1000 characters, 500 nodes, and 50 levels of nesting (each
bracket, operator or call is a level).
"""

from __future__ import annotations

import ast
import keyword
import math
import types
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from .validate import SceneError, _show, number

#: Longest expression text accepted, in characters.
MAX_LENGTH = 1000
#: Most syntax-tree nodes accepted (numbers, names, operators, calls).
MAX_NODES = 500
#: Deepest nesting accepted: brackets, and operators or calls within others.
MAX_DEPTH = 50

#: The functions an expression may call: name -> (numpy function, arity).
FUNCTIONS: Mapping[str, tuple[Callable, int]] = types.MappingProxyType({
    "exp": (np.exp, 1),
    "sin": (np.sin, 1),
    "cos": (np.cos, 1),
    "tan": (np.tan, 1),
    "sqrt": (np.sqrt, 1),
    "log": (np.log, 1),
    "abs": (np.abs, 1),
    "arctan2": (np.arctan2, 2),
    "hypot": (np.hypot, 2),
    "minimum": (np.minimum, 2),
    "maximum": (np.maximum, 2),
})

#: The named constants an expression may use.
CONSTANTS: Mapping[str, float] = types.MappingProxyType({"pi": math.pi, "e": math.e})

_BINARY = {
    ast.Add: np.add,
    ast.Sub: np.subtract,
    ast.Mult: np.multiply,
    ast.Div: np.true_divide,
    ast.Pow: np.power,
}
_UNARY = {ast.USub: np.negative, ast.UAdd: np.positive}

_REFUSED_OPERATORS = {
    ast.FloorDiv: "'//'", ast.Mod: "'%'", ast.MatMult: "'@'",
    ast.LShift: "'<<'", ast.RShift: "'>>'", ast.BitOr: "'|'",
    ast.BitXor: "'^' (write powers as **)", ast.BitAnd: "'&'",
    ast.Not: "'not'", ast.Invert: "'~'",
}

# What a refused kind of node is called in a message.
_REFUSED_NODES = {
    ast.Attribute: "attribute access",
    ast.Subscript: "indexing",
    ast.Slice: "slicing",
    ast.Lambda: "lambda",
    ast.ListComp: "a comprehension",
    ast.SetComp: "a comprehension",
    ast.DictComp: "a comprehension",
    ast.GeneratorExp: "a generator expression",
    ast.List: "a list",
    ast.Tuple: "a tuple",
    ast.Set: "a set",
    ast.Dict: "a dict",
    ast.Compare: "a comparison",
    ast.BoolOp: "'and' / 'or'",
    ast.IfExp: "a conditional expression (if/else)",
    ast.JoinedStr: "an f-string",
    ast.FormattedValue: "an f-string",
    ast.Yield: "yield",
    ast.YieldFrom: "yield",
    ast.Await: "await",
    ast.NamedExpr: "assignment (:=)",
    ast.Starred: "a starred argument (*)",
}


def _allowed(variables, params) -> str:
    """The one-line list of what an expression may contain."""
    def names(items):
        return ", ".join(items) if items else "none"

    return (f"variables: {names(variables)}; parameters: {names(list(params))}; "
            f"constants: {', '.join(CONSTANTS)}; operators: + - * / **; "
            f"functions: {', '.join(FUNCTIONS)}")


# --------------------------------------------------------------------------
# The checked tree: tuples, evaluated by _evaluate

# ("number", float64) | ("variable", name) | ("parameter", name)
# | ("unary", ufunc, operand) | ("binary", ufunc, left, right)
# | ("call", ufunc, (arguments...))


@dataclass(frozen=True)
class Expression:
    """A checked formula, evaluated elementwise on numpy arrays.

    Build one with :func:`compile_expression`; the formula is never run as
    Python code, only walked node by node (see the module docstring).

    Attributes
    ----------
    text : str
        The formula as given.
    variables : tuple of str
        The array names :meth:`__call__` takes, as keywords.
    params : mapping of str to float
        The parameter values (read-only), fixed at compile time.
    """

    text: str
    variables: tuple
    params: Mapping[str, float]
    _tree: tuple = field(repr=False, compare=False)

    def __hash__(self) -> int:
        return hash((self.text, self.variables, tuple(sorted(self.params.items()))))

    def __call__(self, **arrays) -> np.ndarray:
        """Evaluate on arrays, one keyword per variable.

        Parameters
        ----------
        **arrays : array_like
            Exactly the names in :attr:`variables`; they must broadcast
            together. Each is read as ``float64``.

        Returns
        -------
        numpy.ndarray
            A new ``float64`` array of the arrays' common shape, also for a
            constant formula. NaN and infinity are returned as they are (numpy
            warnings are silenced); use :func:`evaluate_finite` to refuse them.

        Raises
        ------
        TypeError
            If a variable is missing or an unknown keyword is given.
        """
        values, shape = _prepare(self.variables, arrays)
        with np.errstate(all="ignore"):
            result = _evaluate(self._tree, values, self.params)
        if (isinstance(result, np.ndarray) and result.shape == shape and result.dtype == np.float64
                and not any(result is value for value in values.values())):
            return result  # a fresh ufunc output: no copy needed
        return _fill(result, shape)


@dataclass(frozen=True)
class FunctionOf:
    """A Python callable wrapped to be called like an :class:`Expression`.

    ``FunctionOf(function, ("x", "y"), {"a": 2})(x=X, y=Y)`` calls
    ``function(X, Y, a=2.0)``: the variable arrays positionally, in the order
    of :attr:`variables`, as read-only ``float64`` arrays, and the parameters
    as keywords (none when there are none), with numpy's floating-point
    warnings silenced as for an :class:`Expression`. The result is broadcast
    to the arrays' common shape as a new ``float64`` array; NaN and infinity
    are kept (see :func:`evaluate_finite`). Build one with :func:`as_function`.

    Attributes
    ----------
    function : callable
        The wrapped callable.
    variables : tuple of str
        The array names, in the order they are passed.
    params : mapping of str to float
        The keyword parameters (read-only).
    key : str
        The key named when the callable returns something unusable.
    """

    function: Callable
    variables: tuple
    params: Mapping[str, float]
    key: str = "z"

    def __hash__(self) -> int:
        return hash((self.function, self.variables, tuple(sorted(self.params.items()))))

    def __call__(self, **arrays) -> np.ndarray:
        """Call the function; see the class docstring for the convention."""
        values, shape = _prepare(self.variables, arrays)
        inputs = []
        for name in self.variables:
            view = values[name].view()
            view.flags.writeable = False
            inputs.append(view)
        with np.errstate(all="ignore"):
            result = self.function(*inputs, **self.params)
        try:
            result = np.asarray(result, dtype=np.float64)
        except (TypeError, ValueError):
            raise SceneError(self.key, f"the function must return numbers, got {_show(result)}") from None
        try:
            return _fill(result, shape)
        except ValueError:
            raise SceneError(
                self.key, f"the function returned shape {result.shape}, "
                f"which does not broadcast to the grid's shape {shape}") from None


def compile_expression(text, variables, params=None, key="z") -> Expression:
    """Check a formula and return it as an :class:`Expression`.

    The text is parsed with ``ast.parse(text, mode="eval")``, which builds a
    syntax tree and runs nothing; the tree is checked against the whitelist
    in the module docstring and kept for :meth:`Expression.__call__` to walk.
    No ``eval``, ``exec`` or code object is involved, so a scene file cannot
    run Python through a formula.

    Parameters
    ----------
    text : str
        The formula, e.g. ``"exp(-x*x - y*y) * cos(0.5*(x*x + y*y))"``.
        Surrounding whitespace is ignored; inside brackets it may span lines.
    variables : tuple of str
        The array names the formula may use (set by the program, not the
        scene file).
    params : dict of str to float, optional
        Named numbers the formula may use. Names must be identifiers distinct
        from the variables, functions and constants; values finite numbers.
    key : str, default "z"
        The key named in errors.

    Returns
    -------
    Expression

    Raises
    ------
    SceneError
        ``key: ...`` for a formula that is not a string, empty, too long, too
        large, too deeply nested, not valid syntax, or uses anything outside
        the whitelist; ``params.<name>: ...`` for a bad parameter.
    ValueError
        If ``variables`` is not a tuple of distinct identifiers that are not
        function or constant names (a programming error, not a scene's).
    """
    variables = _check_variables(variables)
    params = _check_params(params, variables)
    allowed = _allowed(variables, params)
    if not isinstance(text, str):
        raise SceneError(key, f"must be a string holding an expression, got {_show(text)}")
    if len(text) > MAX_LENGTH:
        raise SceneError(key, f"is {len(text):,} characters long, over the limit of {MAX_LENGTH:,}")
    source = text.strip()
    if not source:
        raise SceneError(key, f"is empty; write an expression such as {_example(variables)} ({allowed})")
    if _bracket_depth(source) > MAX_DEPTH:
        raise SceneError(key, f"is nested more than {MAX_DEPTH} levels deep")
    try:
        tree = ast.parse(source, mode="eval")
    except SyntaxError as error:
        raise SceneError(key, f"not a valid expression: {_syntax_reason(error, source)}") from None
    except (RecursionError, MemoryError):
        raise SceneError(key, f"is nested more than {MAX_DEPTH} levels deep") from None
    except ValueError as error:  # e.g. null bytes, on some Python versions
        raise SceneError(key, f"not a valid expression: {error}") from None
    _check_size(tree, key)
    checker = _Checker(source, variables, params, key, allowed)
    return Expression(text, variables, types.MappingProxyType(dict(params)), checker.build(tree.body))


def evaluate_finite(expr, key="z", **arrays) -> np.ndarray:
    """Evaluate ``expr(**arrays)`` and refuse NaN or infinite values.

    Parameters
    ----------
    expr : Expression or FunctionOf
        Anything called with one keyword array per variable, such as
        :func:`as_function` returns.
    key : str, default "z"
        The key named in the error.
    **arrays : array_like
        The variable arrays.

    Returns
    -------
    numpy.ndarray
        The ``float64`` values, all finite.

    Raises
    ------
    SceneError
        ``key: evaluates to NaN or infinity at N of M points, e.g. x=0, y=0
        (gives -inf)``, naming the first such point in C order.
    """
    result = expr(**arrays)
    bad = ~np.isfinite(result)
    count = int(np.count_nonzero(bad))
    if count == 0:
        return result
    message = f"evaluates to NaN or infinity at {count:,} of {result.size:,} points"
    index = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), result.shape))
    names = expr.variables if isinstance(expr, (Expression, FunctionOf)) else tuple(arrays)
    at = ", ".join(
        f"{name}={_number(np.broadcast_to(np.asarray(arrays[name], dtype=np.float64), result.shape)[index])}"
        for name in names if name in arrays)
    if at:
        message += f", e.g. {at}"
    message += f" (gives {_number(result[index])})"
    raise SceneError(key, message)


def as_function(spec, variables, params=None, key="z"):
    """A function of keyword arrays from a formula string or a Python callable.

    Parameters
    ----------
    spec : str or callable
        A string is compiled with :func:`compile_expression`. A callable is
        wrapped in :class:`FunctionOf`: it is called **positionally with the
        variable arrays, in the order of** ``variables``, **plus the
        parameters as keywords** (``f(x, y, a=2.0)``); it may be any Python
        code, since only a program, never a scene file, can pass one. An
        :class:`Expression` or :class:`FunctionOf` is rebuilt for the given
        variables and parameters.
    variables : tuple of str
        The array names.
    params : dict of str to float, optional
        Named numbers, checked as for :func:`compile_expression`.
    key : str, default "z"
        The key named in errors.

    Returns
    -------
    Expression or FunctionOf
        Called as ``f(x=X, y=Y)``, returning a new ``float64`` array of the
        arrays' common shape.

    Raises
    ------
    SceneError
        For a spec that is neither a string nor callable, or as
        :func:`compile_expression` does.
    """
    if isinstance(spec, Expression):
        spec = spec.text
    elif isinstance(spec, FunctionOf):
        spec = spec.function
    if isinstance(spec, str):
        return compile_expression(spec, variables, params, key)
    if callable(spec):
        variables = _check_variables(variables)
        params = _check_params(params, variables)
        return FunctionOf(spec, variables, types.MappingProxyType(dict(params)), key)
    raise SceneError(key, f"must be an expression string or a function, got {_show(spec)}")


# --------------------------------------------------------------------------
# Checks

def _check_variables(variables) -> tuple:
    if isinstance(variables, str) or not isinstance(variables, (tuple, list)):
        raise ValueError(f"variables must be a tuple of names, got {variables!r}")
    variables = tuple(variables)
    for name in variables:
        if not isinstance(name, str) or not name.isidentifier() or keyword.iskeyword(name):
            raise ValueError(f"variable name {name!r} is not an identifier")
        if name in FUNCTIONS or name in CONSTANTS:
            raise ValueError(f"variable name {name!r} is a function or constant name")
    if len(set(variables)) != len(variables):
        raise ValueError(f"variable names must be distinct, got {variables!r}")
    return variables


def _check_params(params, variables) -> dict:
    if params is None:
        return {}
    if not isinstance(params, Mapping):
        raise SceneError("params", f"must be a table of name = number, got {_show(params)}")
    checked = {}
    for name, value in params.items():
        where = f"params.{name}"
        if not isinstance(name, str) or not name.isidentifier() or keyword.iskeyword(name):
            raise SceneError(f"params.{name}" if isinstance(name, str) else "params",
                             f"parameter name {_show(name)} must be an identifier "
                             "(letters, digits and _, not starting with a digit)")
        if name in variables:
            raise SceneError(where, f"clashes with the variable {name!r}; choose another name")
        if name in FUNCTIONS or name in CONSTANTS:
            raise SceneError(where, f"clashes with the {'function' if name in FUNCTIONS else 'constant'} "
                                    f"{name!r}; choose another name")
        checked[name] = number(value, where)
    return checked


def _bracket_depth(source: str) -> int:
    depth = deepest = 0
    for char in source:
        if char in "([{":
            depth += 1
            deepest = max(deepest, depth)
        elif char in ")]}":
            depth -= 1
    return deepest


def _check_size(tree: ast.Expression, key: str) -> None:
    """Count expression nodes and their nesting without recursion."""
    nodes = 0
    stack = [(tree, 0)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, ast.expr):
            nodes += 1
            depth += 1
            if nodes > MAX_NODES:
                raise SceneError(key, f"has more than {MAX_NODES} numbers, names and operators")
            if depth > MAX_DEPTH:
                raise SceneError(key, f"is nested more than {MAX_DEPTH} levels deep")
        stack.extend((child, depth) for child in ast.iter_child_nodes(node))


class _Checker:
    """Turn a parsed tree into the checked tuple tree, refusing the rest."""

    def __init__(self, source, variables, params, key, allowed):
        self.source, self.variables, self.params = source, variables, params
        self.key, self.allowed = key, allowed

    def refuse(self, what: str, node: ast.AST, found: bool = True, verb: str = "is not allowed"):
        segment = ast.get_source_segment(self.source, node) if found else None
        where = f", found {_show(segment)}" if segment else ""
        message = f"{what} {verb}" if verb else what
        raise SceneError(self.key, f"{message}{where} ({self.allowed})")

    def build(self, node: ast.AST) -> tuple:  # depth is bounded by _check_size
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.BinOp):
            ufunc = _BINARY.get(type(node.op))
            if ufunc is None:
                self.refuse(f"operator {_REFUSED_OPERATORS.get(type(node.op), type(node.op).__name__)}", node)
            return ("binary", ufunc, self.build(node.left), self.build(node.right))
        if isinstance(node, ast.UnaryOp):
            ufunc = _UNARY.get(type(node.op))
            if ufunc is None:
                self.refuse(f"operator {_REFUSED_OPERATORS.get(type(node.op), type(node.op).__name__)}", node)
            return ("unary", ufunc, self.build(node.operand))
        if isinstance(node, ast.Call):
            return self.call(node)
        self.refuse(_REFUSED_NODES.get(type(node), type(node).__name__), node)

    def constant(self, node: ast.Constant) -> tuple:
        value = node.value
        if isinstance(value, bool) or value is None or value is Ellipsis:
            self.refuse(f"the constant {value!r}", node)
        if isinstance(value, complex):
            self.refuse("a complex number", node)
        if isinstance(value, (str, bytes)):
            self.refuse("a string" if isinstance(value, str) else "a bytes literal", node)
        if not isinstance(value, (int, float)):  # pragma: no cover - no other literals exist
            self.refuse(f"the literal {type(value).__name__}", node)
        try:
            as_float = np.float64(float(value))
        except OverflowError:
            as_float = np.float64(np.inf)
        if not np.isfinite(as_float):
            raise SceneError(self.key, f"the number {_show(ast.get_source_segment(self.source, node))} "
                                       "is too large for a float64 (at most about 1.8e308)")
        return ("number", as_float)

    def name(self, node: ast.Name) -> tuple:
        name = node.id
        if name in self.variables:
            return ("variable", name)
        if name in self.params:
            return ("parameter", name)
        if name in CONSTANTS:
            return ("number", np.float64(CONSTANTS[name]))
        if name in FUNCTIONS:
            raise SceneError(self.key, f"the function {name!r} must be called, as in {name}"
                                       f"({', '.join(['x'] * FUNCTIONS[name][1])})")
        self.refuse(f"name {name!r}", node, found=False)

    def call(self, node: ast.Call) -> tuple:
        if not isinstance(node.func, ast.Name):
            callee = _show(ast.get_source_segment(self.source, node.func))
            self.refuse(f"calling {callee} is not allowed; call a function by its bare name, as in sin(x)",
                        node, found=False, verb="")
        name = node.func.id
        if name not in FUNCTIONS:
            kind = ("variable" if name in self.variables else "parameter" if name in self.params
                    else "constant" if name in CONSTANTS else None)
            if kind:
                self.refuse(f"{name!r} is a {kind}, not a function, so {name}(...)", node, found=False)
            self.refuse(f"function {name!r}", node)
        if node.keywords:
            raise SceneError(self.key, f"keyword arguments are not allowed in {name}(); "
                                       "pass arguments by position")
        for argument in node.args:
            if isinstance(argument, ast.Starred):
                raise SceneError(self.key, f"starred arguments are not allowed in {name}(); "
                                           "pass arguments by position")
        ufunc, arity = FUNCTIONS[name]
        if len(node.args) != arity:
            plural = "argument" if arity == 1 else "arguments"
            raise SceneError(self.key, f"{name}() takes {arity} {plural}, got {len(node.args)}")
        return ("call", ufunc, tuple(self.build(argument) for argument in node.args))


# --------------------------------------------------------------------------
# Evaluation

def _evaluate(tree: tuple, values: dict, params: Mapping[str, float]):
    kind = tree[0]
    if kind == "number":
        return tree[1]
    if kind == "variable":
        return values[tree[1]]
    if kind == "parameter":
        return np.float64(params[tree[1]])
    if kind == "unary":
        return tree[1](_evaluate(tree[2], values, params))
    if kind == "binary":
        return tree[1](_evaluate(tree[2], values, params), _evaluate(tree[3], values, params))
    return tree[1](*(_evaluate(argument, values, params) for argument in tree[2]))  # "call"


def _prepare(variables: tuple, arrays: dict):
    """The arrays as float64, keyed by name, and their broadcast shape."""
    missing = [name for name in variables if name not in arrays]
    extra = [name for name in arrays if name not in variables]
    if missing or extra:
        wanted = ", ".join(variables) or "none"
        problem = (f"missing {', '.join(missing)}" if missing else "") + \
                  ("; " if missing and extra else "") + \
                  (f"unexpected {', '.join(extra)}" if extra else "")
        raise TypeError(f"expression takes the arrays {wanted}: {problem}")
    values = {name: np.asarray(arrays[name], dtype=np.float64) for name in variables}
    shape = np.broadcast_shapes(*(value.shape for value in values.values()))
    return values, shape


def _fill(result, shape) -> np.ndarray:
    """A new float64 array of ``shape`` holding ``result`` (broadcast)."""
    out = np.empty(shape, dtype=np.float64)
    out[...] = np.broadcast_to(result, shape)
    return out


def _example(variables) -> str:
    if not variables:
        return "2*pi"
    return " + ".join(f"sin({name})" for name in variables[:2])


def _syntax_reason(error: SyntaxError, source: str) -> str:
    reason = error.msg or "invalid syntax"
    lines = source.split("\n")
    if not error.lineno or error.lineno > len(lines):
        return reason
    line = lines[error.lineno - 1]
    if not error.offset or error.offset > len(line):
        return reason + (" at the end" if error.lineno == len(lines) else f" at the end of line {error.lineno}")
    if len(lines) > 1:
        return reason + f" at line {error.lineno}, column {error.offset}"
    return reason + f" at column {error.offset}"


def _number(value) -> str:
    return f"{float(value):.6g}"
