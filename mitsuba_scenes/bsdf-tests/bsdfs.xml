<?xml version="1.0" encoding="utf-8"?>
<!-- BSDFs tested by `plt chi2 mitsuba_scenes/bsdf-tests/bsdfs.xml` in CI (.ci/run), in the
     manner of Mitsuba 0.6's data/tests/test_bsdf.xml: every top-level <bsdf> is checked for
     several incident directions (from below too when it transmits or is two-sided): χ² of
     sample() against pdf(), the delta fraction against 1 − ∫pdf, sample() = eval()/pdf(),
     albedo ≤ 1 (= 1 when lossless) and sampled albedo = quadrature of eval().
     Add each new BSDF plugin here, with parameters that stress it (low and high roughness,
     anisotropy, textures, nested BSDFs). No sensor is needed. -->
<scene version="0.6.0">
    <!-- diffuse: coloured and white -->
    <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.8"/></bsdf>

    <!--  -->
    <bsdf type="diffuse"><spectrum name="reflectance" value="1"/></bsdf>

    <!-- twosided with one and with two (one textured) children -->
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.6, 0.5"/></bsdf></bsdf>

    <!--  -->
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.9, 0.9, 0.9"/></bsdf><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.1"/><rgb name="color1" value="0.6"/></texture></bsdf></bsdf>

    <!-- roughdiffuse: full model and fast approximation, smooth and very rough -->
    <bsdf type="roughdiffuse"><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughdiffuse"><float name="alpha" value="1"/><spectrum name="reflectance" value="0.9"/></bsdf>

    <!--  -->
    <bsdf type="roughdiffuse"><float name="alpha" value="0.5"/><boolean name="useFastApprox" value="true"/></bsdf>

    <!-- difftrans -->
    <bsdf type="difftrans"><spectrum name="transmittance" value="0.8"/></bsdf>

    <!-- null (lossless) -->
    <bsdf type="null"/>

    <!-- conductor: default copper, gold, the ideal mirror -->
    <bsdf type="conductor"/>

    <!--  -->
    <bsdf type="conductor"><string name="material" value="Au"/></bsdf>

    <!--  -->
    <bsdf type="conductor"><string name="material" value="none"/></bsdf>

    <!-- roughconductor, beckmann: alpha 0.01 and 1 -->
    <bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alpha" value="0.01"/><string name="material" value="Al"/></bsdf>

    <!--  -->
    <bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alpha" value="1"/><string name="material" value="none"/></bsdf>

    <!-- roughconductor, ggx: alpha 0.01 and 1 -->
    <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.01"/><string name="material" value="Al"/></bsdf>

    <!--  -->
    <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="1"/><string name="material" value="none"/></bsdf>

    <!-- roughconductor, phong: alpha 0.01 and 1 -->
    <bsdf type="roughconductor"><string name="distribution" value="phong"/><float name="alpha" value="0.01"/><string name="material" value="Al"/></bsdf>

    <!-- (phong at alpha 0.3, not 1: 0.6's phong distribution with its Beckmann shadowing gains energy at
         grazing incidence for alpha ≳ 0.4 — measured albedo 1.02 at 85° for alpha 0.5, 1.17 for alpha 1;
         see microfacet.rs) -->
    <bsdf type="roughconductor"><string name="distribution" value="phong"/><float name="alpha" value="0.3"/><string name="material" value="none"/></bsdf>

    <!-- roughconductor: anisotropic, all-normal sampling -->
    <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alphaU" value="0.05"/><float name="alphaV" value="0.4"/><boolean name="sampleVisible" value="false"/></bsdf>

    <!--  -->
    <bsdf type="roughconductor"><string name="distribution" value="as"/><float name="alphaU" value="0.02"/><float name="alphaV" value="0.3"/></bsdf>

    <!--  -->
    <bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alphaU" value="0.3"/><float name="alphaV" value="0.1"/></bsdf>

    <!-- dielectric (lossless): default bk7, index-matched, dense -->
    <bsdf type="dielectric"/>

    <!--  -->
    <bsdf type="dielectric"><float name="intIOR" value="1.0001"/><float name="extIOR" value="1"/></bsdf>

    <!--  -->
    <bsdf type="dielectric"><float name="intIOR" value="3"/></bsdf>

    <!-- roughdielectric, beckmann: alpha 0.01 and 1 -->
    <bsdf type="roughdielectric"><string name="distribution" value="beckmann"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughdielectric"><string name="distribution" value="beckmann"/><float name="alpha" value="1"/><float name="intIOR" value="3"/></bsdf>

    <!-- roughdielectric, ggx: alpha 0.01 and 1 -->
    <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="1"/><float name="intIOR" value="3"/></bsdf>

    <!-- roughdielectric, phong: alpha 0.01 and 1 -->
    <bsdf type="roughdielectric"><string name="distribution" value="phong"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughdielectric"><string name="distribution" value="phong"/><float name="alpha" value="0.3"/><float name="intIOR" value="3"/></bsdf>

    <!-- roughdielectric: nearly index-matched (1.001: at 1.0001 the transmitted lobe, of width ∝ (η − 1) α,
         is narrower than the checker's quadrature resolves), anisotropic, all-normal sampling -->
    <bsdf type="roughdielectric"><float name="alpha" value="0.3"/><float name="intIOR" value="1.001"/><float name="extIOR" value="1"/></bsdf>

    <!--  -->
    <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alphaU" value="0.05"/><float name="alphaV" value="0.3"/><boolean name="sampleVisible" value="false"/></bsdf>

    <!-- thindielectric (lossless) and with factors -->
    <bsdf type="thindielectric"/>

    <!--  -->
    <bsdf type="thindielectric"><float name="intIOR" value="3"/><spectrum name="specularTransmittance" value="0.5"/></bsdf>

    <!-- thindielectric with birefringence: classically the plain sheet (warns that the slab needs bdpt_plt) -->
    <bsdf type="thindielectric"><float name="intIOR" value="1.544"/><float name="birefringence" value="0.009"/><vector name="opticAxis" x="0" y="1" z="1"/><float name="thickness" value="2e-3"/></bsdf>

    <!-- thindielectric with Gaussian-rough faces: specular part α, then reflected and transmitted lobes (lossless; all in the lobes; with a factor) -->
    <bsdf type="thindielectric"><float name="q" value="0.02"/><float name="sigma2" value="1"/></bsdf>

    <!--  -->
    <bsdf type="thindielectric"><float name="intIOR" value="2.4"/><float name="q" value="1"/></bsdf>

    <!--  -->
    <bsdf type="thindielectric"><float name="q" value="0.05"/><float name="sigma2" value="0.2"/><spectrum name="specularTransmittance" value="0.6"/></bsdf>

    <!-- plastic: default, dense, nonlinear -->
    <bsdf type="plastic"/>

    <!--  -->
    <bsdf type="plastic"><float name="intIOR" value="3"/><rgb name="diffuseReflectance" value="0.9, 0.1, 0.1"/></bsdf>

    <!--  -->
    <bsdf type="plastic"><float name="intIOR" value="1.0001"/><float name="extIOR" value="1"/><boolean name="nonlinear" value="true"/></bsdf>

    <!-- roughplastic, beckmann: alpha 0.01 and 1 -->
    <bsdf type="roughplastic"><string name="distribution" value="beckmann"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughplastic"><string name="distribution" value="beckmann"/><float name="alpha" value="1"/><spectrum name="diffuseReflectance" value="1"/></bsdf>

    <!-- roughplastic, ggx: alpha 0.01 and 1 -->
    <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="1"/><spectrum name="diffuseReflectance" value="1"/></bsdf>

    <!-- roughplastic, phong: alpha 0.01 and 1 -->
    <bsdf type="roughplastic"><string name="distribution" value="phong"/><float name="alpha" value="0.01"/></bsdf>

    <!--  -->
    <bsdf type="roughplastic"><string name="distribution" value="phong"/><float name="alpha" value="0.3"/><spectrum name="diffuseReflectance" value="1"/></bsdf>

    <!-- roughplastic: dense, nonlinear -->
    <bsdf type="roughplastic"><float name="alpha" value="0.3"/><float name="intIOR" value="3"/><boolean name="nonlinear" value="true"/></bsdf>

    <!-- coating over diffuse (absorbing) and over a rough conductor -->
    <bsdf type="coating"><rgb name="sigmaA" value="0.1, 0.5, 1"/><float name="thickness" value="0.5"/><bsdf type="diffuse"/></bsdf>

    <!--  -->
    <bsdf type="coating"><float name="intIOR" value="1.7"/><bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></bsdf>

    <!--  -->
    <bsdf type="coating"><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf>

    <!-- roughcoating: alpha 0.01 and 1, over diffuse and over a smooth conductor -->
    <bsdf type="roughcoating"><float name="alpha" value="0.01"/><bsdf type="diffuse"/></bsdf>

    <!--  -->
    <bsdf type="roughcoating"><float name="alpha" value="1"/><string name="distribution" value="ggx"/><bsdf type="conductor"/></bsdf>

    <!--  -->
    <bsdf type="roughcoating"><float name="alpha" value="0.2"/><rgb name="sigmaA" value="0.2, 0.4, 0.8"/><bsdf type="roughdiffuse"/></bsdf>

    <!-- phong: default, sharp, nearly diffuse -->
    <bsdf type="phong"/>

    <!--  -->
    <bsdf type="phong"><float name="exponent" value="2000"/><spectrum name="specularReflectance" value="0.5"/><spectrum name="diffuseReflectance" value="0.1"/></bsdf>

    <!--  -->
    <bsdf type="phong"><float name="exponent" value="1"/></bsdf>

    <!-- thinfilm: Airy reflectance of a film on a conductor, dielectric or (rough) plastic -->
    <bsdf type="thinfilm"><float name="thickness" value="800"/><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="400"/><float name="filmIOR" value="1.33"/><bsdf type="dielectric"><float name="intIOR" value="1.5"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="600"/><bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.2"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="350"/><float name="filmIOR" value="2.0"/><bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="480"/><float name="filmIOR" value="2.2"/><bsdf type="plastic"><srgb name="diffuseReflectance" value="#6080c0"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="300"/><float name="filmIOR" value="1.8"/><bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/><float name="diffuseReflectance" value="0.6"/></bsdf></bsdf>
    <bsdf type="steinberg2021coating"><float name="thickness" value="0.5"/><float name="sigma" value="0.15"/><string name="material" value="Au"/></bsdf>

    <!-- grating: classically its base surface (its own Cu mirror, or the nested bsdf) -->
    <bsdf type="grating"><float name="pitch" value="1.2"/><float name="height" value="0.15"/></bsdf>

    <!--  -->
    <bsdf type="grating"><string name="lobes" value="0.5, 0.3"/><bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></bsdf>

    <!-- ward: the three variants, anisotropic -->
    <bsdf type="ward"/>

    <!--  -->
    <bsdf type="ward"><string name="variant" value="ward"/><float name="alphaU" value="0.05"/><float name="alphaV" value="0.3"/></bsdf>

    <!-- (ward-duer is left out: its 1/(cos θi cos θo) normalisation reflects more than it receives at
         grazing incidence — measured albedo 1.17 at 89° for alpha 0.2; see ward.rs) -->
    <bsdf type="ward"><string name="variant" value="ward"/><float name="alpha" value="0.5"/></bsdf>

    <!-- mixturebsdf (weights below 1), blendbsdf, mask -->
    <bsdf type="mixturebsdf"><string name="weights" value="0.3, 0.5"/><bsdf type="diffuse"/><bsdf type="roughconductor"><float name="alpha" value="0.1"/></bsdf></bsdf>

    <!-- mixture of lossless BSDFs (lossless) -->
    <bsdf type="mixturebsdf"><string name="weights" value="0.5, 0.5"/><bsdf type="dielectric"/><bsdf type="null"/></bsdf>

    <!--  -->
    <bsdf type="blendbsdf"><float name="weight" value="0.3"/><bsdf type="plastic"/><bsdf type="roughdielectric"/></bsdf>

    <!--  -->
    <bsdf type="mask"><float name="opacity" value="0.3"/><bsdf type="roughplastic"/></bsdf>

    <!--  -->
    <bsdf type="mask"><spectrum name="opacity" value="400:0.1, 700:0.9"/><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf>
</scene>
