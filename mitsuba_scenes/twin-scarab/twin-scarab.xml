<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo (bdpt_plt), the paper's Fig. 11 idea: three identical thin-film "scarabs" (spheres with a
     400 nm film of n = 1.6 on a dull metal of η = 1.2 + 1.2i, whose reflectance is near the film's own, so that the fringes have full contrast), each in its own
     booth (black walls keep the other lights out) and lit from above and behind by its own light (1 m away, radiance 3), so
     that the highlight is seen at about 60° incidence, where the film's internally reflected beams are
     sheared apart. The lights differ in size and in their radiators' coherence area A (Omega = 1e-6 sr):
     left, small (A = 1e-10 m²: σ ≈ 30 µm ≫ the shear, the saturated Airy colours of the film); middle
     (A = 1e-6 m², the paper's default: σ ≈ 0.3 µm, about the shear, partly washed out); right, large
     (A = 1e-2 m²: σ ≈ 3 nm, the incoherent sum of the beams: the colours wash out).
     Parameters: $res (256), $spp (16), $wavelengths per path (16), $thickness of the film (400 nm), $floor reflectance (0.6). -->
<scene version="0.6.0">
    <default name="res" value="256"/>
    <default name="wavelengths" value="16"/>
    <default name="spp" value="16"/>
    <default name="thickness" value="400"/>
    <default name="floor" value="0.6"/>

    <integrator type="bdpt_plt">
        <integer name="spectralSamples" value="$wavelengths"/>
        <integer name="maxDepth" value="3"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="toWorld">
            <lookat origin="0, 1.0, 3.4" target="0, 0.5, 0" up="0, 1, 0"/>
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

    <bsdf type="thinfilm" id="scarab">
        <float name="thickness" value="$thickness"/>
        <float name="filmIOR" value="1.6"/>
        <bsdf type="conductor">
            <spectrum name="eta" value="1.2"/>
            <spectrum name="k" value="1.2"/>
        </bsdf>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- a black wall between two booths -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale x="1.5" y="1.5"/>
            <rotate y="1" angle="90"/>
            <translate x="-0.55" y="1.5" z="-1"/>
        </transform>
        <ref id="black"/>
    </shape>

    <!-- a black wall between two booths -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale x="1.5" y="1.5"/>
            <rotate y="1" angle="90"/>
            <translate x="0.55" y="1.5" z="-1"/>
        </transform>
        <ref id="black"/>
    </shape>

    <!-- the small light's booth -->
    <shape type="sphere">
        <point name="center" x="-1.1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <ref id="scarab"/>
    </shape>
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="0.1"/>
            <lookat origin="-1.1, 1.2, -0.6" target="-1.1, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="3, 3, 3"/>
            <float name="A" value="1e-10"/>
            <float name="Omega" value="1e-6"/>
        </emitter>
    </shape>

    <!-- the middle light's booth -->
    <shape type="sphere">
        <point name="center" x="0.0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <ref id="scarab"/>
    </shape>
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="0.2"/>
            <lookat origin="0.0, 1.2, -0.6" target="0.0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="3, 3, 3"/>
            <float name="A" value="1e-6"/>
            <float name="Omega" value="1e-6"/>
        </emitter>
    </shape>

    <!-- the large light's booth -->
    <shape type="sphere">
        <point name="center" x="1.1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <ref id="scarab"/>
    </shape>
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="0.35"/>
            <lookat origin="1.1, 1.2, -0.6" target="1.1, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="3, 3, 3"/>
            <float name="A" value="1e-2"/>
            <float name="Omega" value="1e-6"/>
        </emitter>
    </shape>

    <!-- a grey floor -->
    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="$floor, $floor, $floor"/>
        </bsdf>
    </shape>
</scene>
