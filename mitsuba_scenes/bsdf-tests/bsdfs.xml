<?xml version="1.0" encoding="utf-8"?>
<!-- BSDFs tested by `plt chi2 mitsuba_scenes/bsdf-tests/bsdfs.xml` in CI (.ci/run), in the
     manner of Mitsuba 0.6's data/tests/test_bsdf.xml: every top-level <bsdf> is checked for
     several incident directions (from below too when it transmits or is two-sided): χ² of
     sample() against pdf(), the delta fraction against 1 − ∫pdf, sample() = eval()/pdf(),
     albedo ≤ 1 (= 1 when lossless) and sampled albedo = quadrature of eval().
     Add each new BSDF plugin here, with parameters that stress it (low and high roughness,
     anisotropy, textures, nested BSDFs). No sensor is needed. -->
<scene version="0.6.0">
    <bsdf type="diffuse">
        <rgb name="reflectance" value="0.2, 0.5, 0.8"/>
    </bsdf>

    <bsdf type="diffuse">
        <spectrum name="reflectance" value="1"/>
    </bsdf>

    <bsdf type="twosided">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.6, 0.5"/>
        </bsdf>
    </bsdf>

    <bsdf type="twosided">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9, 0.9, 0.9"/>
        </bsdf>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.1"/>
                <rgb name="color1" value="0.6"/>
            </texture>
        </bsdf>
    </bsdf>
</scene>
