<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt): photoelasticity in polarised skylight, as a car's rear window shows its stress
     pattern through polarising sunglasses. The stressed window of stressed-window.xml (a 1 mm
     thindielectric sheet, Δn = $stress × the grey level of stress.png, optic axis in the plane at 45°)
     seen against the blue sky 90° away from the sun, where Rayleigh scattering polarises the skylight
     most: the sun is straight above the camera's horizontal view (sunDirection +y), and the sky is tilted
     by 25° (its toWorld) so that the whole view lies above its horizon, 65° up in the south. The sky
     itself is the first polariser (its light is polarised along the image's x), the sensor's analyser at
     90° the second: around the window the sky goes dark where it is polarised, and the window's
     retardance shows as coloured isochromatic fringes. Parameters as stressed-window.xml, plus
     $polarization (1: the Rayleigh pattern; 0: unpolarised sky, where the fringes vanish) and $scale
     (the sky's radiance scale). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="16"/>
    <default name="spp" value="16"/>
    <default name="analyser" value="90"/>
    <default name="useAnalyser" value="true"/>
    <default name="stress" value="2e-3"/>
    <default name="polarization" value="1"/>
    <default name="scale" value="8"/>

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

    <!-- the light: the Hosek–Wilkie sky, polarised by the Rayleigh pattern about the sun -->
    <emitter type="sky">
        <vector name="sunDirection" x="0" y="1" z="0"/>
        <float name="turbidity" value="2.5"/>
        <float name="scale" value="$scale"/>
        <float name="polarization" value="$polarization"/>
        <transform name="toWorld">
            <rotate x="1" angle="-25"/>
        </transform>
    </emitter>
</scene>
