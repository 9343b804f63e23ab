<?xml version="1.0" encoding="UTF-8"?>
<!-- Fixed-time signal at J (link indices as netconvert numbers them:
     0 NJ->JS, 1 EJ->JW, 2 SJ->JE, 3 SJ->JN, 4 and 5 WJ->JE):
     east-west green 30 s, then north-south 30 s, 3 s amber each. -->
<tlLogics>
  <tlLogic id="J" type="static" programID="busca" offset="0">
    <phase duration="30" state="rGrrGG"/>
    <phase duration="3" state="ryrryy"/>
    <phase duration="30" state="GrGGrr"/>
    <phase duration="3" state="yryyrr"/>
  </tlLogic>
</tlLogics>
