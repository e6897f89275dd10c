MODULE Weld_T_ROB1
    ! weldop 0.1.0 - cell whitebody_dual_irb2400 - task T_ROB1
    ! seed 1 - inputs sha256 c943c268f7f5f902e0a83ecf9783cd56f026dec3b03ccea16268c54e507669c5
    ! timing model: ruckig; cycle time 32.169 s, interlock waits 0.000 s
    ! weld order: 22 27 28 24 23 31 30 29 20 19 25 26 21
    ! generated: change the cell file and plan again rather than editing this module

    PERS tasks taskList{2} := [["T_ROB1"],["T_ROB2"]];
    VAR syncident syncStart;
    VAR syncident syncEnd;
    PERS tooldata tGun1 := [TRUE,[[0.000,0.000,250.000],[1.000000,0.000000,0.000000,0.000000]],[12,[0.000,0.000,100.000],[1,0,0,0],0,0,0]];
    PERS wobjdata wobjPart := [FALSE,TRUE,"",[[0.000,0.000,700.000],[1.000000,0.000000,0.000000,0.000000]],[[0,0,0],[1,0,0,0]]];
    CONST speeddata vAir := [2000,500,5000,1000];
    CONST speeddata vApproach := [500,500,5000,1000];
    CONST zonedata zAir := [FALSE,20,30,30,3,30,3];
    CONST zonedata zApproach := [FALSE,5,7.5,7.5,0.75,7.5,0.75];
    CONST jointtarget jHome := [[0.0000,-30.0000,0.0000,0.0000,60.0000,0.0000],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pHome := [[0.000,-776.032,852.461],[0.353553,-0.612372,0.612372,0.353553],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 22, tong pose 1
    CONST robtarget pA022 := [[100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW022 := [[100.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR022 := [[100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV022_027_1 := [[140.000,-375.000,195.000],[0.167601,-0.956938,0.167601,0.167601],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV022_027_2 := [[140.000,-405.000,165.000],[0.277490,-0.876926,0.277490,0.277490],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV022_027_3 := [[145.000,-405.000,135.000],[0.349239,-0.796301,0.349239,0.349239],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 27, tong pose 1
    CONST robtarget pA027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW027 := [[150.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 28, tong pose 1
    CONST robtarget pA028 := [[400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW028 := [[400.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR028 := [[400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_024_1 := [[422.500,-377.500,105.000],[0.427120,-0.672833,0.427120,0.427120],[-1,-1,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_024_2 := [[445.000,-405.000,135.000],[0.334676,-0.814847,0.334676,0.334676],[-1,-2,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_024_3 := [[460.000,-405.000,165.000],[0.258209,-0.894419,0.258209,0.258209],[-1,-2,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_024_4 := [[477.500,-390.000,180.000],[0.190828,-0.943798,0.190828,0.190828],[-1,-2,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV028_024_5 := [[495.000,-375.000,195.000],[0.120383,-0.978020,0.120383,0.120383],[-1,-2,0,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 24, tong pose 1
    CONST robtarget pA024 := [[500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW024 := [[500.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR024 := [[500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 23, tong pose 1
    CONST robtarget pA023 := [[300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW023 := [[300.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR023 := [[300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV023_031_1 := [[295.000,-285.000,195.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV023_031_2 := [[305.000,-240.000,150.000],[0.000000,1.000000,0.000000,0.000000],[-1,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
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
    CONST robtarget pV029_020_1 := [[-295.000,-255.000,165.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV029_020_2 := [[-300.000,-285.000,195.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 20, tong pose 1
    CONST robtarget pA020 := [[-300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW020 := [[-300.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR020 := [[-300.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 19, tong pose 1
    CONST robtarget pA019 := [[-500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW019 := [[-500.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR019 := [[-500.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV019_025_1 := [[-440.000,-375.000,195.000],[0.190057,-0.944264,0.190057,0.190057],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV019_025_2 := [[-435.000,-405.000,165.000],[0.289920,-0.864777,0.289920,0.289920],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV019_025_3 := [[-425.000,-405.000,135.000],[0.357264,-0.785549,0.357264,0.357264],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 25, tong pose 1
    CONST robtarget pA025 := [[-400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW025 := [[-400.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR025 := [[-400.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 26, tong pose 1
    CONST robtarget pA026 := [[-150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW026 := [[-150.000,-300.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR026 := [[-150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],[0,0,-1,1],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV026_021_1 := [[-110.000,-405.000,135.000],[0.325433,-0.826003,0.325433,0.325433],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV026_021_2 := [[-100.000,-405.000,165.000],[0.247208,-0.903695,0.247208,0.247208],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pV026_021_3 := [[-100.000,-370.000,200.000],[0.113434,-0.980509,0.113434,0.113434],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    ! joint 21, tong pose 1
    CONST robtarget pA021 := [[-100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pW021 := [[-100.000,-330.000,150.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pR021 := [[-100.000,-330.000,200.000],[0.000000,1.000000,0.000000,0.000000],[0,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];

    PROC main()
        ConfJ \On;
        ConfL \On;
        WaitSyncTask syncStart, taskList;
        MoveAbsJ jHome, vAir, fine, tGun1;
        ! joint 22
        MoveJ pA022, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW022, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR022, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV022_027_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV022_027_2, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV022_027_3, vAir, zAir, tGun1 \WObj:=wobjPart;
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
        MoveJ pV028_024_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV028_024_2, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV028_024_3, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV028_024_4, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV028_024_5, vAir, zAir, tGun1 \WObj:=wobjPart;
        ! joint 24
        MoveJ pA024, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW024, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR024, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 23
        MoveJ pA023, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW023, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR023, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV023_031_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV023_031_2, vAir, zAir, tGun1 \WObj:=wobjPart;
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
        MoveJ pV029_020_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV029_020_2, vAir, zAir, tGun1 \WObj:=wobjPart;
        ! joint 20
        MoveJ pA020, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW020, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR020, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        ! joint 19
        MoveJ pA019, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW019, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR019, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveJ pV019_025_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV019_025_2, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV019_025_3, vAir, zAir, tGun1 \WObj:=wobjPart;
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
        MoveJ pV026_021_1, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV026_021_2, vAir, zAir, tGun1 \WObj:=wobjPart;
        MoveJ pV026_021_3, vAir, zAir, tGun1 \WObj:=wobjPart;
        ! joint 21
        MoveJ pA021, vAir, zApproach, tGun1 \WObj:=wobjPart;
        MoveL pW021, vApproach, fine, tGun1 \WObj:=wobjPart;
        WeldSpot 0.5;
        MoveL pR021, vApproach, zApproach, tGun1 \WObj:=wobjPart;
        MoveAbsJ jHome, vAir, fine, tGun1;
        WaitSyncTask syncEnd, taskList;
    ENDPROC

    PROC WeldSpot(num weldTime)
        ! close the tong, hold for the weld time (s), open the tong
        SetDO doGunOpen, 0;
        SetDO doGunClose, 1;
        WaitTime weldTime;
        SetDO doGunClose, 0;
        SetDO doGunOpen, 1;
    ENDPROC
ENDMODULE
