<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt): Brewster's angle. A smooth glass floor (n = 1.5) seen at Brewster's angle,
     atan 1.5 = 56.3° from its normal, through the sensor's analyser. The glass mirrors a bright panel
     and two diffuse balls; near the image centre the reflection is purely s-polarised, i.e. along the
     image's x (0°). With the analyser at 90° ($analyser, the default) the reflection vanishes there and
     the balls, seen directly (unpolarised), are halved; at 0° the reflection is passed whole.
     Parameters: $res (256), $spp (16), $wavelengths per path (16), $useAnalyser (true; false: no analyser, e.g. for the
     degree-of-polarisation preview), $analyser angle (90). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="16"/>
    <default name="spp" value="16"/>
    <default name="analyser" value="90"/>
    <default name="useAnalyser" value="true"/>

    <integrator type="bdpt_plt">
        <integer name="spectralSamples" value="$wavelengths"/>
        <integer name="maxDepth" value="4"/>
    </integrator>

    <!-- 5 m from the origin at 56.31° from the vertical: (0, 5 cos, 5 sin) -->
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <float name="polarizer" value="$analyser"/>
        <boolean name="isPolarizer" value="$useAnalyser"/>
        <transform name="toWorld">
            <lookat origin="0, 2.7735, 4.1603" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sampleCount" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>

    <!-- the glass floor: one smooth interface, air above, glass below -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="20"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="dielectric">
            <float name="intIOR" value="1.5"/>
            <float name="extIOR" value="1"/>
        </bsdf>
    </shape>

    <!-- the panel, mirrored at the image centre: facing the camera's mirror image point -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale x="2.5" y="1.2"/>
            <lookat origin="0, 2.7735, -4.1603" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="3, 3, 3"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.9" y="0.45" z="-0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.25, 0.15"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.9" y="0.45" z="0.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.4, 0.8"/></bsdf>
    </shape>

    <!-- a dim grey sky so that the balls are lit from everywhere -->
    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.15, 0.15"/>
    </emitter>
</scene>
