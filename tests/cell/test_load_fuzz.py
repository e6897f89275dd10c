"""Fuzz: the sample cell mutated at one key at a time (deleted, or given a value of
another type or range) is either loaded or refused with an InputError naming the file;
never another exception."""

import copy

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import BASE, IRB2400_URDF, write_cell
from weldop.cell import load_cell
from weldop.errors import InputError


def paths(node, prefix=()):
    """Every key path of the document (dict keys and list indices)."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append(prefix + (k,))
            out += paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append(prefix + (i,))
            out += paths(v, prefix + (i,))
    return out


PATHS = [p for p in paths(BASE) if p[-1] != "urdf"]  # the URDF path is rewritten by write_cell
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8), st.lists(st.integers(-5, 5), max_size=7), st.dictionaries(st.text(max_size=4), st.integers(),
                                                                                    max_size=2),
)


def mutated_cell(tmp_path, base, path, delete, value):
    """A cell file of ``base`` with the key at ``path`` deleted or given ``value`` (URDFs by
    absolute path where they are still given)."""
    doc = copy.deepcopy(base)
    parent = doc
    for k in path[:-1]:
        parent = parent[k]
    if delete:
        parent.pop(path[-1])  # a dict key or a list item
    else:
        parent[path[-1]] = value
    for r in doc.get("robots", []) if isinstance(doc.get("robots"), list) else []:
        if isinstance(r, dict) and "urdf" in r:
            r["urdf"] = str(IRB2400_URDF)
    return write_cell(tmp_path, text=yaml.safe_dump(doc, sort_keys=False))


@settings(max_examples=100, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(PATHS), delete=st.booleans(), value=VALUES)
def test_one_mutated_key_loads_or_is_refused_cleanly(tmp_path, path, delete, value):
    cell_file = mutated_cell(tmp_path, BASE, path, delete, value)
    try:
        load_cell(cell_file)
    except InputError as exc:
        assert str(cell_file) in str(exc) and "\n" not in str(exc)


def test_huge_numbers_are_refused(tmp_path):
    import pytest

    doc = copy.deepcopy(BASE)
    doc["robots"][0]["tool"]["mass_kg"] = 1e300
    for r in doc["robots"]:
        r["urdf"] = str(IRB2400_URDF)
    with pytest.raises(InputError, match="robots.0..tool.mass_kg: expected a number of magnitude at most"):
        load_cell(write_cell(tmp_path, text=yaml.safe_dump(doc, sort_keys=False)))


SMALL = None


def _small_base():
    global SMALL
    if SMALL is None:
        from conftest import small_doc

        SMALL = small_doc()
        SMALL["weld_joints"] = SMALL["weld_joints"][:4]
    return SMALL


@settings(max_examples=50, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from([p for p in paths(_small_base()) if p[-1] != "urdf"]), delete=st.booleans(), value=VALUES)
def test_weldop_check_on_a_mutated_cell_ends_in_a_status_not_a_traceback(tmp_path, capsys, path, delete, value):
    """`weldop check` in-process on the small cell mutated at one key: exit 0, 1 or 2, and at
    most one line on stderr (the refusal)."""
    from weldop import cli

    cell_file = mutated_cell(tmp_path, _small_base(), path, delete, value)
    capsys.readouterr()
    status = cli.main(["check", str(cell_file)])
    err = capsys.readouterr().err
    assert status in (0, 1, 2), (path, value, err)
    assert len(err.strip().splitlines()) <= 1 and "Traceback" not in err, (path, value, err)
