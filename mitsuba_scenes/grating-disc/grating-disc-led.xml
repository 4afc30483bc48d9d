<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt): grating-disc-sun.xml's brake-disc-like grating (an aluminium annulus with
     circular grooves, Λ = 4 µm) under a 1 mm² LED at 1 m instead of the sun, at the same irradiance.
     The LED's radiators (A = 1 mm², Ω = 1e-6 sr, the paper's defaults) give σ ≈ 0.2 µm at 1 m, below
     Λ: every diffraction order broadens far beyond the angle between colours, and the sun's
     saturated rainbow streaks become a pale glow over the whole disc.
     One scene unit is 5 cm (sceneUnit 0.05): the disc is 10 cm across.
     Parameters: $res (256), $spp (4), $wavelengths per path (4), $elevation of the light (35°,
     behind the disc, as the sun's). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="4"/>
    <default name="spp" value="4"/>
    <default name="elevation" value="35"/>

    <integrator type="bdpt_plt">
        <integer name="spectralSamples" value="$wavelengths"/>
        <integer name="maxDepth" value="2"/>
        <float name="sceneUnit" value="0.05"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="toWorld">
            <lookat origin="0, 1.9, 2.6" target="0, 0, 0.1" up="0, 1, 0"/>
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

    <!-- the LED: a 1 mm square (0.02 scene units) at 1 m (20 units), facing the disc from the sun's
         direction. Its radiance, 1.2e4, gives the disc the sun's irradiance (the floor, diffuse, is
         as bright as under the sun, within 10 %); the disc's highlight is then about 100 times
         dimmer than the sun's streaks, since the LED's broad lobes spread the same light over the
         whole disc (view it with plt convert and an exposure of about +6 EV).
         Its radiators have the paper's defaults A = 1 mm², Omega = 1e-6 sr. -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="0.01"/>
            <translate z="-20"/>
            <rotate x="1" angle="$elevation"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="1.2e4, 1.2e4, 1.2e4"/>
            <float name="A" value="1e-6"/>
            <float name="Omega" value="1e-6"/>
        </emitter>
    </shape>

    <!-- a dark floor -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.01"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.08, 0.08, 0.08"/>
        </bsdf>
    </shape>

    <!-- the disc: circular grooves about its centre (radial grating, uv centred on it) -->
    <shape type="obj">
        <string name="filename" value="disc.obj"/>
        <transform name="toWorld">
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="grating">
            <float name="pitch" value="4"/>
            <float name="height" value="0.25"/>
            <string name="gratingType" value="radial"/>
            <string name="material" value="Al"/>
        </bsdf>
    </shape>
</scene>
