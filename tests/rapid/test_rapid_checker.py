"""The test-side RAPID checker must reject bad modules (so that passing it means something)."""

import pytest

from rapid_checker import RapidCheckError, check_module

GOOD = """MODULE Weld_T_ROB1
    ! a comment
    PERS tooldata tGun1 := [TRUE,[[0,0,250],[1,0,0,0]],[12,[0,0,100],[1,0,0,0],0,0,0]];
    PERS wobjdata wobjPart := [FALSE,TRUE,"",[[0,0,700],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
    CONST speeddata vAir := [2000,500,5000,1000];
    CONST zonedata zAir := [FALSE,20,30,30,3,30,3];
    CONST jointtarget jHome := [[0,-30,0,0,60,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW001 := [[1,2,3],[0.707107,0,0.707107,0],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    PROC main()
        ConfJ \\On;
        MoveAbsJ jHome, vAir, fine, tGun1;
        MoveL pW001, vAir, zAir, tGun1 \\WObj:=wobjPart;
        WeldSpot 0.5;
    ENDPROC
    PROC WeldSpot(num weldTime)
        WaitTime weldTime;
    ENDPROC
ENDMODULE
"""


def test_good_module_passes():
    mod = check_module(GOOD)
    assert [r.name for r in mod.routines] == ["main", "WeldSpot"]


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("MoveL pW001, vAir", "MoveL pW002, vAir", "not declared"),
        ("MoveL pW001, vAir", "MoveL jHome, vAir", "argument 1 is jointtarget, expected robtarget"),
        ("[0,0,-1,1],[9E+09", "[0,0,-1],[9E+09", "confdata"),
        ("[[1,2,3],[0.707107,0,0.707107,0]", "[[1,2,3],[0.8,0,0.707107,0]", "quaternion norm"),
        ("[[1,2,3],[0.707107", "[[1,2],[0.707107", "expected 3 fields"),
        ("CONST zonedata zAir := [FALSE,20,30,30,3,30,3];", "CONST zonedata zAir := [FALSE,20,30,30,3,30];",
         "expected 7 fields"),
        ("[12,[0,0,100]", "[0,[0,0,100]", "mass must be > 0"),
        ("pW001 :=", "pW001_this_name_is_far_too_long_for_rapid :=", "at most 32"),
        ("CONST speeddata vAir", "CONST speeddata v100", "predefined"),
        ("CONST speeddata vAir := [2000,500,5000,1000];", "CONST speeddata MODULE := [2000,500,5000,1000];",
         "reserved word"),
        ("PROC WeldSpot(num weldTime)", "PROC WeldSpot(num weldTime, num force)", "expected 2 arguments"),
        ("WeldSpot 0.5;", "WeldSpotX 0.5;", "undeclared routine"),
        ("\\WObj:=wobjPart", "\\WObj:=vAir", "expected wobjdata"),
        ("\\WObj:=wobjPart", "\\Tool:=tGun1", "unknown optional argument"),
        ("ConfJ \\On;", "ConfJ;", "exactly one of"),
        ("ENDMODULE", "", "missing ENDMODULE"),
        ("    ENDPROC\n    PROC WeldSpot", "    PROC WeldSpot", "syntax"),
        ("MoveL pW001, vAir, zAir, tGun1", "MoveL pW001 vAir, zAir, tGun1", "syntax"),
        ("PROC main()", "PROC start()", "no PROC main"),
        ("CONST robtarget pW001", "CONST robtarget jHome", "declared twice"),
    ],
)
def test_bad_modules_rejected(old, new, message):
    assert old in GOOD
    with pytest.raises(RapidCheckError) as info:
        check_module(GOOD.replace(old, new, 1))
    assert message in str(info.value)


def test_external_signals_must_be_named():
    text = GOOD.replace("WaitTime weldTime;", "SetDO doGun, 1;\n        WaitTime weldTime;")
    with pytest.raises(RapidCheckError, match="not declared"):
        check_module(text)
    check_module(text, {"doGun": "signaldo"})
