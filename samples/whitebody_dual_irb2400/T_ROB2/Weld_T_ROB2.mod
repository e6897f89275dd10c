MODULE Weld_T_ROB2
    ! weldop 0.1.0 - cell whitebody_dual_irb2400 - task T_ROB2
    ! seed 1 - inputs sha256 e07317a475d136d086efa099b769c6e79347964b03483299628af59576a08de6
    ! timing model: ruckig; cycle time 30.907 s, interlock waits 0.000 s
    ! weld order: 5 4 3 2 1 6 7 8 16 17 18 15 14 13 9 10 12 11
    ! targets: pA approach, pW weld, pR retract (joint id), pV via and pT transition points of the air move between two joints (H: home)
    ! interlocks: none
    ! gun I/O: doGun2Close, doGun2Open (EIO_weldop.cfg)
    ! start: not within 2 deg of jHome on every axis: message and stop; then home at 250 mm/s
    ! a partner task missing at an interlock or at the end for 120 s: message and stop; start again to wait once more
    ! generated: change the cell file and plan again rather than editing this module

    PERS tasks taskList{2} := [["T_ROB1"],["T_ROB2"]];
    VAR syncident syncStart;
    VAR syncident syncEnd;
    CONST num syncTimeout := 120;
    VAR string syncPoint := "";
    TASK PERS tooldata tGun2 := [TRUE,[[0.000,0.000,250.000],[1.000000,0.000000,0.000000,0.000000]],[12,[0.000,0.000,100.000],[1,0,0,0],0.049,0.049,0.02786]];
    TASK PERS wobjdata wobjPart := [FALSE,TRUE,"",[[0.000,0.000,700.000],[1.000000,0.000000,0.000000,0.000000]],[[0,0,0],[1,0,0,0]]];
    CONST speeddata vAir := [2000,500,5000,1000];
    CONST speeddata vApproach := [500,500,5000,1000];
    CONST speeddata vHome := [250,500,5000,1000];
    CONST zonedata zAir := [FALSE,20,30,30,3,30,3];
    CONST zonedata zApproach := [FALSE,5,7.5,7.5,0.75,7.5,0.75];
    CONST zonedata zAir1 := [FALSE,1,1.5,1.5,0.15,1.5,0.15];  ! air zone cut: clearance less the margin
    CONST zonedata zAir5 := [FALSE,5,7.5,7.5,0.75,7.5,0.75];  ! air zone cut: clearance less the margin
    CONST zonedata zAir7 := [FALSE,7,10.5,10.5,1.05,10.5,1.05];  ! air zone cut: clearance less the margin
    CONST zonedata zAir14 := [FALSE,14,21,21,2.1,21,2.1];  ! air zone cut: clearance less the margin
    CONST zonedata zAir16 := [FALSE,16,24,24,2.4,24,2.4];  ! air zone cut: clearance less the margin
    CONST jointtarget jHome := [[0.0000,-30.0000,0.0000,0.0000,60.0000,0.0000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST num homeTolerance := 2;
    ! joint 5, tong pose -1
    CONST robtarget pA005 := [[-100.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW005 := [[-100.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR005 := [[-100.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 4, tong pose -1
    CONST robtarget pA004 := [[-200.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW004 := [[-200.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR004 := [[-200.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 3, tong pose -1
    CONST robtarget pA003 := [[-300.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW003 := [[-300.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR003 := [[-300.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 2, tong pose -1
    CONST robtarget pA002 := [[-400.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW002 := [[-400.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR002 := [[-400.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 1, tong pose -1
    CONST robtarget pA001 := [[-500.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW001 := [[-500.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR001 := [[-500.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV001_006_1 := [[-486.260,253.937,140.399],[0.003674,-0.001656,-0.999954,0.008699],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 6, tong pose -1
    CONST robtarget pA006 := [[-450.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW006 := [[-450.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR006 := [[-450.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 7, tong pose -1
    CONST robtarget pA007 := [[-300.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW007 := [[-300.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR007 := [[-300.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 8, tong pose -1
    CONST robtarget pA008 := [[-150.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW008 := [[-150.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR008 := [[-150.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 16, tong pose -1
    CONST robtarget pA016 := [[100.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW016 := [[100.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR016 := [[100.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 17, tong pose -1
    CONST robtarget pA017 := [[300.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW017 := [[300.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR017 := [[300.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 18, tong pose -1
    CONST robtarget pA018 := [[500.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW018 := [[500.000,200.000,2.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR018 := [[500.000,200.000,52.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV018_015_1 := [[534.341,261.696,147.555],[0.004781,-0.003900,0.999928,-0.010289],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 15, tong pose -1
    CONST robtarget pA015 := [[540.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW015 := [[540.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR015 := [[540.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 14, tong pose -1
    CONST robtarget pA014 := [[420.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW014 := [[420.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR014 := [[420.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 13, tong pose -1
    CONST robtarget pA013 := [[300.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW013 := [[300.000,330.000,150.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR013 := [[300.000,330.000,200.000],[0.000000,0.000000,1.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV013_009_1 := [[232.776,280.553,240.337],[0.002243,-0.188443,0.947366,-0.258809],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV013_009_2 := [[0.000,392.216,237.535],[0.541675,0.454519,-0.454519,0.541675],[0,0,-2,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 9, tong pose -1
    CONST robtarget pA009 := [[0.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-2,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW009 := [[0.000,300.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-2,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR009 := [[0.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-2,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 10, tong pose -1
    CONST robtarget pA010 := [[80.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW010 := [[80.000,300.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR010 := [[80.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV010_012_1 := [[128.562,451.410,-73.776],[0.463795,0.550798,-0.531828,0.445730],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV010_012_2 := [[264.242,459.611,-86.904],[0.471955,0.563529,-0.522863,0.431633],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 12, tong pose -1
    CONST robtarget pA012 := [[350.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW012 := [[350.000,300.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR012 := [[350.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 11, tong pose -1
    CONST robtarget pA011 := [[270.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW011 := [[270.000,300.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR011 := [[270.000,350.000,75.000],[0.500000,0.500000,-0.500000,0.500000],[0,0,-3,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV011_H_1 := [[441.746,508.616,206.512],[0.139390,-0.158097,0.849574,-0.483528],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];

    PROC main()
        ConfJ \On;
        ConfL \On;
        IF NOT AtHome() THEN
            ErrWrite "weldop: not at home", "T_ROB2: an axis is off jHome by > homeTolerance" \RL2:="start again to move home at reduced speed (vHome)";
            Stop;
        ENDIF
        MoveAbsJ jHome, vHome, fine, tGun2;
        WaitSyncTask syncStart, taskList;
        ! joint 5
        MoveJ pA005, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW005, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR005, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 4
        MoveJ pA004, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW004, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR004, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 3
        MoveJ pA003, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW003, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR003, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 2
        MoveJ pA002, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW002, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR002, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 1
        MoveJ pA001, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW001, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR001, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        MoveJ pV001_006_1, vAir, zAir5, tGun2 \WObj:=wobjPart;
        ! joint 6
        MoveJ pA006, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW006, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR006, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 7
        MoveJ pA007, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW007, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR007, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 8
        MoveJ pA008, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW008, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR008, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 16
        MoveJ pA016, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW016, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR016, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 17
        MoveJ pA017, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW017, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR017, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 18
        MoveJ pA018, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW018, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR018, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        MoveJ pV018_015_1, vAir, zAir5, tGun2 \WObj:=wobjPart;
        ! joint 15
        MoveJ pA015, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW015, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR015, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 14
        MoveJ pA014, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW014, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR014, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 13
        MoveJ pA013, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW013, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR013, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        MoveJ pV013_009_1, vAir, zAir, tGun2 \WObj:=wobjPart;
        MoveJ pV013_009_2, vAir, zAir1, tGun2 \WObj:=wobjPart;
        ! joint 9
        MoveJ pA009, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW009, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR009, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 10
        MoveJ pA010, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW010, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR010, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        MoveJ pV010_012_1, vAir, zAir14, tGun2 \WObj:=wobjPart;
        MoveJ pV010_012_2, vAir, zAir16, tGun2 \WObj:=wobjPart;
        ! joint 12
        MoveJ pA012, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW012, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR012, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        ! joint 11
        MoveJ pA011, vAir, zApproach, tGun2 \WObj:=wobjPart;
        MoveL pW011, vApproach, fine, tGun2 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR011, vApproach, zApproach, tGun2 \WObj:=wobjPart;
        MoveJ pV011_H_1, vAir, zAir7, tGun2 \WObj:=wobjPart;
        MoveAbsJ jHome, vAir, fine, tGun2;
        syncPoint := "syncEnd: every task at home";
        WaitSyncTask syncEnd, taskList \TimeOut:=syncTimeout;
    ERROR
        IF ERRNO = ERR_WAITSYNCTASK THEN
            ErrWrite "weldop: interlock timeout", "T_ROB2: no partner task for 120 s at" \RL2:=syncPoint;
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
        SetDO doGun2Open, 0;
        SetDO doGun2Close, 1;
        WaitTime weldTime;
        SetDO doGun2Close, 0;
        SetDO doGun2Open, 1;
    ENDPROC
ENDMODULE
