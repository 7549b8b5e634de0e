<?xml version="1.0" encoding="UTF-8"?>
<document version="1.2.0">
  <chunks next_id="2" active_id="1">
    <chunk id="1" label="Main" enabled="true">
      <sensors next_id="2">
        <sensor id="0" label="cam" type="frame">
          <resolution width="640" height="480"/>
          <calibration type="frame" class="initial"><resolution width="640" height="480"/><f>500</f></calibration>
          <calibration type="frame" class="adjusted">
            <resolution width="640" height="480"/>
            <f>512.5</f><cx>3.5</cx><cy>-2</cy><b1>1.5</b1><b2>0.25</b2><k1>-0.1</k1><p1>0.001</p1><p2>-0.002</p2>
          </calibration>
        </sensor>
        <sensor id="1" label="old" type="frame">
          <resolution width="100" height="80"/>
          <calibration type="frame" class="adjusted"><fx>90</fx><fy>88</fy><cx>51</cx><cy>39</cy><p1>0.01</p1><p2>0.02</p2></calibration>
        </sensor>
      </sensors>
      <components><component id="0"><transform><rotation>1 0 0 0 1 0 0 0 1</rotation><translation>10 20 30</translation><scale>2</scale></transform></component></components>
      <cameras next_id="3">
        <camera id="0" label="a.jpg" sensor_id="0" component_id="0" enabled="true">
          <transform>1 0 0 1 0 1 0 2 0 0 1 3 0 0 0 1</transform>
        </camera>
        <group id="0" label="g"><camera id="1" label="b.jpg" sensor_id="1" enabled="false"><transform>0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1</transform></camera></group>
        <camera id="2" label="c.jpg" sensor_id="0"/>
      </cameras>
      <transform><rotation>0 -1 0 1 0 0 0 0 1</rotation><translation>-3.9e6 3.4e6 3.7e6</translation><scale>1.5</scale></transform>
      <frames next_id="1"><frame id="0"><cameras>
        <camera camera_id="0"><photo path="../images/a.jpg"/></camera>
        <camera camera_id="2"><photo path="c.jpg"/></camera>
      </cameras><point_cloud><points path="points0.ply"/><projections camera_id="0" path="projections0.ply"/></point_cloud></frame></frames>
    </chunk>
  </chunks>
</document>