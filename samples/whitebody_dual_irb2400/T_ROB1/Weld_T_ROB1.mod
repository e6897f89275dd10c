MODULE Weld_T_ROB1
    ! weldop 0.1.0 - cell whitebody_dual_irb2400 - task T_ROB1
    ! seed 1 - inputs sha256 e07317a475d136d086efa099b769c6e79347964b03483299628af59576a08de6
    ! timing model: ruckig; cycle time 23.994 s, interlock waits 0.000 s
    ! weld order: 31 30 29 19 20 21 22 23 24 25 26 27 28
    ! targets: pA approach, pW weld, pR retract (joint id), pV via and pT transition points of the air move between two joints (H: home)
    ! interlocks: none
    ! gun I/O: doGun1Close, doGun1Open (EIO_weldop.cfg)
    ! start: not within 2 deg of jHome on every axis: message and stop; then home at 250 mm/s
    ! a partner task missing at an interlock or at the end for 120 s: message and stop; start again to wait once more
    ! generated: change the cell file and plan again rather than editing this module

    PERS tasks taskList{2} := [["T_ROB1"],["T_ROB2"]];
    VAR syncident syncStart;
    VAR syncident syncEnd;
    CONST num syncTimeout := 120;
    VAR string syncPoint := "";
    TASK PERS tooldata tGun1 := [TRUE,[[0.000,0.000,250.000],[1.000000,0.000000,0.000000,0.000000]],[12,[0.000,0.000,100.000],[1,0,0,0],0.049,0.049,0.02786]];
    TASK PERS wobjdata wobjPart := [FALSE,TRUE,"",[[0.000,0.000,700.000],[1.000000,0.000000,0.000000,0.000000]],[[0,0,0],[1,0,0,0]]];
    CONST speeddata vAir := [2000,500,5000,1000];
    CONST speeddata vApproach := [500,500,5000,1000];
    CONST speeddata vHome := [250,500,5000,1000];
    CONST zonedata zAir := [FALSE,20,30,30,3,30,3];
    CONST zonedata zApproach := [FALSE,5,7.5,7.5,0.75,7.5,0.75];
    CONST zonedata zAir5 := [FALSE,5,7.5,7.5,0.75,7.5,0.75];  ! air zone cut: clearance less the margin
    CONST zonedata zAir6 := [FALSE,6,9,9,0.9,9,0.9];  ! air zone cut: clearance less the margin
    CONST zonedata zAir7 := [FALSE,7,10.5,10.5,1.05,10.5,1.05];  ! air zone cut: clearance less the margin
    CONST zonedata zAir17 := [FALSE,17,25.5,25.5,2.55,25.5,2.55];  ! air zone cut: clearance less the margin
    CONST jointtarget jHome := [[0.0000,-30.0000,0.0000,0.0000,60.0000,0.0000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST num homeTolerance := 2;
    CONST robtarget pVH_031_1 := [[124.937,-385.126,534.570],[0.249428,-0.892399,0.369644,0.069087],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 31, tong pose 1
    CONST robtarget pA031 := [[300.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW031 := [[300.000,-200.000,2.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR031 := [[300.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 30, tong pose 1
    CONST robtarget pA030 := [[0.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW030 := [[0.000,-200.000,2.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR030 := [[0.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 29, tong pose 1
    CONST robtarget pA029 := [[-300.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW029 := [[-300.000,-200.000,2.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR029 := [[-300.000,-200.000,52.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV029_019_1 := [[-420.177,-256.346,143.560],[0.009852,-0.999930,-0.005515,0.003558],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 19, tong pose 1
    CONST robtarget pA019 := [[-500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW019 := [[-500.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR019 := [[-500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 20, tong pose 1
    CONST robtarget pA020 := [[-300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW020 := [[-300.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR020 := [[-300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 21, tong pose 1
    CONST robtarget pA021 := [[-100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW021 := [[-100.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR021 := [[-100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 22, tong pose 1
    CONST robtarget pA022 := [[100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW022 := [[100.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR022 := [[100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 23, tong pose 1
    CONST robtarget pA023 := [[300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW023 := [[300.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR023 := [[300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 24, tong pose 1
    CONST robtarget pA024 := [[500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW024 := [[500.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR024 := [[500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV024_025_1 := [[-153.447,-119.587,177.158],[0.405703,-0.857728,0.246959,0.196771],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV024_025_2 := [[-539.895,-436.499,242.478],[0.469826,-0.507494,0.436031,0.575839],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 25, tong pose 1
    CONST robtarget pA025 := [[-400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW025 := [[-400.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR025 := [[-400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 26, tong pose 1
    CONST robtarget pA026 := [[-150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW026 := [[-150.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR026 := [[-150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 27, tong pose 1
    CONST robtarget pA027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW027 := [[150.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 28, tong pose 1
    CONST robtarget pA028 := [[400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW028 := [[400.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR028 := [[400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_H_1 := [[520.897,-518.714,223.133],[0.461783,-0.472762,0.716420,0.223595],[-1,-1,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];

    PROC main()
        ConfJ \On;
        ConfL \On;
        IF NOT AtHome() THEN
            ErrWrite "weldop: not at home", "T_ROB1: an axis is off jHome by > homeTolerance" \RL2:="start again to move home at reduced speed (vHome)";
            Stop;
        ENDIF
        MoveAbsJ jHome, vHome, fine, tGun1;
        WaitSyncTask syncStart, taskList;
        MoveJ pVH_031_1, vAir, zAir17, tGun1 \WObj:=wobjPart;
        ! joint 31
        MoveJ pA031, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW031, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR031, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 30
        MoveJ pA030, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW030, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR030, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 29
        MoveJ pA029, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW029, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR029, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV029_019_1, vAir, zAir6, tGun1 \WObj:=wobjPart;
        ! joint 19
        MoveJ pA019, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW019, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR019, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 20
        MoveJ pA020, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW020, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR020, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 21
        MoveJ pA021, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW021, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR021, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 22
        MoveJ pA022, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW022, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR022, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 23
        MoveJ pA023, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW023, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR023, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 24
        MoveJ pA024, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW024, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR024, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV024_025_1, vAir, zAir5, tGun1 \WObj:=wobjPart;
        MoveJ pV024_025_2, vAir, zAir5, tGun1 \WObj:=wobjPart;
        ! joint 25
        MoveJ pA025, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW025, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR025, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 26
        MoveJ pA026, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW026, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR026, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 27
        MoveJ pA027, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW027, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR027, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 28
        MoveJ pA028, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW028, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR028, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV028_H_1, vAir, zAir7, tGun1 \WObj:=wobjPart;
        MoveAbsJ jHome, vAir, fine, tGun1;
        syncPoint := "syncEnd: every task at home";
        WaitSyncTask syncEnd, taskList \TimeOut:=syncTimeout;
    ERROR
        IF ERRNO = ERR_WAITSYNCTASK THEN
            ErrWrite "weldop: interlock timeout", "T_ROB1: no partner task for 120 s at" \RL2:=syncPoint;
            Stop;
            ResetRetryCount;
            RETRY;
        ENDIF
    ENDPROC

    FUNC bool AtHome()
        VAR jointtarget jNow;
        jNow := CJointT();
        RETURN Abs(jNow.robax.rax_1 - jHome.robax.rax_1) <= homeTolerance AND
            Abs(jNow.robax.rax_2 - jHome.robax.rax_2) <= homeTolerance AND
            Abs(jNow.robax.rax_3 - jHome.robax.rax_3) <= homeTolerance AND
            Abs(jNow.robax.rax_4 - jHome.robax.rax_4) <= homeTolerance AND
            Abs(jNow.robax.rax_5 - jHome.robax.rax_5) <= homeTolerance AND
            Abs(jNow.robax.rax_6 - jHome.robax.rax_6) <= homeTolerance;
    ENDFUNC

    PROC WeldSpot(num weldTime)
        ! close the gun, hold for the weld time (s), open the gun
        SetDO doGun1Open, 0;
        SetDO doGun1Close, 1;
        WaitTime weldTime;
        SetDO doGun1Close, 0;
        SetDO doGun1Open, 1;
    ENDPROC
ENDMODULE
