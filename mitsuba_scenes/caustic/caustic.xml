<?xml version="1.0" encoding="utf-8"?>
<!-- A glass caustic for bdpt: a dielectric sphere on a diffuse floor under a small area light.
     Parameters: $res (128), $spp (64), $integrator (bdpt), $lightSize (half edge of the light, 0.1), $radiance (800). -->
<scene version="0.6.0">
    <default name="res" value="128"/>
    <default name="spp" value="64"/>
    <default name="integrator" value="bdpt"/>
    <default name="lightSize" value="0.1"/>
    <default name="radiance" value="800"/>

    <integrator type="$integrator">
        <integer name="maxDepth" value="10"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="toWorld">
            <lookat origin="0, 2.2, 3.6" target="0, 0.35, 0" up="0, 1, 0"/>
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

    <!-- the floor: 6 × 6, grey -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <!-- the glass ball (BK7 by default), resting on the floor -->
    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric"/>
    </shape>

    <!-- a small light facing down, low behind the ball: the caustic falls in front of the ball -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="$lightSize"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3" y="1.6" z="-2"/>
        </transform>
        <emitter type="area">
            <spectrum name="radiance" value="$radiance"/>
        </emitter>
    </shape>
</scene>
