<?xml version="1.0" encoding="UTF-8"?>
<!-- busca netsim test network: one signalised junction J, four arms.
     Build: netconvert -c cross.netccfg (tests do it at test time). -->
<nodes>
  <node id="W" x="-400" y="0" type="priority"/>
  <node id="S" x="0" y="-400" type="priority"/>
  <node id="N" x="0" y="400" type="priority"/>
  <node id="J" x="0" y="0" type="traffic_light" tl="J"/>
  <node id="E" x="600" y="0" type="priority"/>
</nodes>
