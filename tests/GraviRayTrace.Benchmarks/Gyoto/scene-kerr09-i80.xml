<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- The issue's throughput scene for GYOTO 1.4.4 at its default integrator settings:
     spin 0.9, observer at r = 1000 M, inclination 80 degrees, 256 x 256 pixels over +-12 M
     (field of view 24/1000 rad), opaque thin disc from 0 to 20 M.
     RMAX is replaced by compare.sh: GYOTO stops an outgoing photon at r = RMax, where without it
     (the default) an escaping photon is integrated for its whole iteration budget (about 11 rays/s). -->
<Scenery>
  <Metric kind="KerrBL">
    <Spin> 0.9 </Spin>
  </Metric>
  <Screen>
    <Distance unit="geometrical"> 1000. </Distance>
    <Time unit="geometrical_time"> 1000. </Time>
    <Inclination unit="degree"> 80. </Inclination>
    <PALN> 3.14159265358979323846 </PALN>
    <FieldOfView> 0.024 </FieldOfView>
    <Resolution> 256 </Resolution>
  </Screen>
  <Astrobj kind="ThinDisk">
    <InnerRadius> 0. </InnerRadius>
    <OuterRadius> 20. </OuterRadius>
    <RMax> RMAX </RMax>
  </Astrobj>
  <Quantities> Intensity </Quantities>
</Scenery>
