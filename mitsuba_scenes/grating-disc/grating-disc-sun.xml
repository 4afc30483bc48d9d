<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt): a brake-disc-like grating (an aluminium annulus with circular grooves,
     Λ = 4 µm) under the sun: the sun's coherence (σ ≈ 60 µm ≫ Λ) keeps the diffraction orders
     sharp, so the disc shows the saturated rainbow streaks of a CD. grating-disc-led.xml is the same
     disc under a 1 mm² LED at 1 m with the same irradiance, whose weak coherence (σ ≈ 0.2 µm)
     smears the orders into a paler glow.
     One scene unit is 5 cm (sceneUnit 0.05): the disc is 10 cm across.
     Parameters: $res (256), $spp (16), $wavelengths per path (4), $sunY (0.7: the sun direction is (0, sunY, −1), 35° high behind the disc), $sunScale (0.01). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="4"/>
    <default name="spp" value="16"/>
    <default name="sunY" value="0.7"/>
    <default name="sunScale" value="0.01"/>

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

    <!-- the sun: Mitsuba's sun disk (0.27° in radius: its reflection in a diffraction order is about
         a pixel wide at 64 × 64; a delta light would alias into fireflies) with the sun's coherence (the distance and source_area
         defaults), behind the disc 35° high, shining toward the camera's side -->
    <emitter type="sun">
        <vector name="sunDirection" x="0" y="$sunY" z="-1"/>
        <float name="sunRadiusScale" value="1"/>
        <float name="scale" value="$sunScale"/>
    </emitter>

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
