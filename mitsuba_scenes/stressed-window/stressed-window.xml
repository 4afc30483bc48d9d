<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt): photoelasticity. A stressed window (a 1 mm thindielectric sheet whose
     birefringence Δn follows a ring-loaded stress pattern, stress.png: Δn = 2e-3 × grey level, up to
     2 µm of retardance, optic axis in the plane at 45°) seen against a large white area light through
     two crossed polarisers: a polarizer sheet at 0° behind the window and the sensor's analyser at 90°.
     Where the window retards by δ the crossed pair passes sin²(δ/2) of the light (half of it, the
     unpolarised light is halved first): the isochromatic fringes, coloured because δ = 2π Δn d / λ.
     Around the window the crossed polarisers are dark. Unpolarised light + a polariser sheet, so the
     scene means the same with the polarised sky.
     Parameters: $res (256), $spp (16), $wavelengths per path (16), $useAnalyser (true; false: no analyser, e.g. for the
     degree-of-polarisation preview), $analyser angle (90: crossed; 0: parallel, the complementary
     colours), $stress (2e-3: Δn at grey level 1). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="16"/>
    <default name="spp" value="16"/>
    <default name="analyser" value="90"/>
    <default name="useAnalyser" value="true"/>
    <default name="stress" value="2e-3"/>

    <integrator type="bdpt_plt">
        <integer name="spectralSamples" value="$wavelengths"/>
        <integer name="maxDepth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <float name="polarizer" value="$analyser"/>
        <boolean name="isPolarizer" value="$useAnalyser"/>
        <transform name="toWorld">
            <lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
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

    <!-- the window: 2 × 2, facing the camera, 30 cm in front of the first polariser -->
    <shape type="rectangle">
        <bsdf type="thindielectric">
            <float name="intIOR" value="1.5"/>
            <texture type="bitmap" name="birefringence">
                <string name="filename" value="stress.png"/>
                <float name="gamma" value="1"/>
                <string name="channel" value="r"/>
                <string name="filterType" value="bilinear"/>
            </texture>
            <float name="birefringenceScale" value="$stress"/>
            <float name="thickness" value="1e-3"/>
            <vector name="opticAxis" x="1" y="1" z="0"/>
        </bsdf>
    </shape>

    <!-- the first polariser: a sheet larger than the view, transmission axis along the image's x -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="4"/>
            <translate z="-0.3"/>
        </transform>
        <bsdf type="polarizer">
            <float name="theta" value="0"/>
        </bsdf>
    </shape>

    <!-- the light: a large white panel behind everything, facing the camera -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="5"/>
            <translate z="-1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="2, 2, 2"/>
        </emitter>
    </shape>
</scene>
