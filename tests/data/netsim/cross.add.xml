<?xml version="1.0" encoding="UTF-8"?>
<!-- Bus stops of the test network: one per line before the junction, and
     "shared", served by both lines after it. -->
<additional>
  <busStop id="a1" lane="WJ_0" startPos="180" endPos="200" name="line A, first stop"/>
  <busStop id="b1" lane="SJ_0" startPos="180" endPos="200" name="line B, first stop"/>
  <busStop id="shared" lane="JE_0" startPos="280" endPos="300" name="both lines"/>
</additional>
