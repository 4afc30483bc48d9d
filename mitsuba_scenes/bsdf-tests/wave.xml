<?xml version="1.0" encoding="utf-8"?>
<!-- The scalar envelopes of the wave BSDFs (what bdpt_plt samples), tested by
     `plt chi2 --wave mitsuba_scenes/bsdf-tests/wave.xml` in CI. Each line is one plugin as a scene
     would write it; the rough microfacet plugins map to Gaussian surfaces. -->
<scene version="0.6.0">
    <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.8"/></bsdf>
    <bsdf type="conductor"><string name="material" value="Au"/><float name="q" value="0.05"/><float name="sigma2" value="0.5"/></bsdf>
    <bsdf type="conductor"><string name="material" value="Al"/><float name="q" value="0.3"/><float name="sigma2" value="0.001"/></bsdf>
    <bsdf type="conductor"><string name="material" value="Cu"/></bsdf>
    <bsdf type="dielectric"><float name="intIOR" value="1.5"/><float name="q" value="0.05"/><float name="sigma2" value="1"/></bsdf>
    <bsdf type="dielectric"><float name="intIOR" value="2.4"/><float name="q" value="0.2"/><float name="sigma2" value="0.01"/></bsdf>
    <bsdf type="dielectric"/>
    <bsdf type="conductor"><string name="material" value="Ag"/><float name="q" value="0.05"/><string name="psd" value="kcorrelation"/><float name="B" value="1"/><float name="C" value="2"/></bsdf>
    <bsdf type="dielectric"><float name="intIOR" value="1.5"/><float name="q" value="0.1"/><string name="psd" value="kcorrelation"/><float name="B" value="0.3"/><float name="C" value="1.5"/></bsdf>
    <bsdf type="roughconductor"><float name="alpha" value="0.3"/></bsdf>
    <bsdf type="roughdielectric"><float name="alpha" value="0.2"/></bsdf>
    <bsdf type="polarizer"><float name="theta" value="30"/></bsdf>
    <bsdf type="retarder"><float name="theta" value="45"/></bsdf>
    <bsdf type="twosided"><bsdf type="conductor"><float name="q" value="0.1"/><float name="sigma2" value="0.2"/></bsdf></bsdf>
    <bsdf type="mask"><float name="opacity" value="0.4"/><bsdf type="diffuse"/></bsdf>
    <bsdf type="mixturebsdf"><string name="weights" value="0.3, 0.6"/><bsdf type="diffuse"/><bsdf type="conductor"><float name="q" value="0.1"/><float name="sigma2" value="0.2"/></bsdf></bsdf>
    <bsdf type="blendbsdf"><float name="weight" value="0.25"/><bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf>
    <bsdf type="phong"/>
    <bsdf type="roughplastic"/>
    <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.4"/><rgb name="diffuseReflectance" value="0.8, 0.2, 0.1"/></bsdf>
    <bsdf type="plastic"><float name="intIOR" value="1.6"/></bsdf>
    <bsdf type="coating"><float name="intIOR" value="1.7"/><bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></bsdf>
    <bsdf type="ward"/>
    <bsdf type="thinfilm"><float name="thickness" value="800"/><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="400"/><float name="filmIOR" value="1.33"/><bsdf type="dielectric"><float name="intIOR" value="1.5"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="600"/><bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.2"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="350"/><float name="filmIOR" value="2.0"/><bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="480"/><float name="filmIOR" value="2.2"/><bsdf type="plastic"><srgb name="diffuseReflectance" value="#6080c0"/></bsdf></bsdf>
    <bsdf type="thinfilm"><float name="thickness" value="300"/><float name="filmIOR" value="1.8"/><bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/><float name="diffuseReflectance" value="0.6"/></bsdf></bsdf>
    <bsdf type="steinberg2021coating"><float name="thickness" value="0.5"/><float name="sigma" value="0.15"/><string name="material" value="Au"/></bsdf>
    <bsdf type="thindielectric"/>
    <bsdf type="thindielectric"><float name="intIOR" value="1.658"/><float name="birefringence" value="-0.172"/><float name="thickness" value="1e-4"/><vector name="opticAxis" x="1" y="0.5" z="0.7"/><spectrum name="specularTransmittance" value="0.8"/></bsdf>
    <bsdf type="thindielectric"><float name="q" value="0.02"/><float name="sigma2" value="1"/></bsdf>
    <bsdf type="thindielectric"><float name="intIOR" value="1.544"/><float name="birefringence" value="0.009"/><vector name="opticAxis" x="1" y="0" z="0"/><float name="q" value="0.5"/><float name="sigma2" value="0.3"/><spectrum name="specularTransmittance" value="0.7"/></bsdf>
    <bsdf type="difftrans"><spectrum name="transmittance" value="0.8"/></bsdf>
    <bsdf type="grating"><float name="pitch" value="1.2"/><float name="height" value="0.15"/></bsdf>
    <bsdf type="grating"><float name="pitch" value="0.8"/><string name="lobes" value="0.6, 0.3, 0.1"/><float name="q" value="0.3"/><float name="lobesSamplingWeight" value="0.5"/><bsdf type="conductor"><string name="material" value="Ag"/></bsdf></bsdf>
    <bsdf type="grating"><float name="pitch" value="0.6"/><float name="height" value="0.2"/><string name="gratingType" value="radial"/><string name="material" value="Au"/></bsdf>
    <bsdf type="grating"><float name="pitch" value="2"/><float name="height" value="0.3"/><boolean name="gratingInDirectionU" value="false"/><integer name="lobeCount" value="5"/><bsdf type="dielectric"><float name="intIOR" value="1.5"/></bsdf></bsdf>
    <bsdf type="grating"><float name="pitch" value="1.5"/><float name="height" value="0.2"/><bsdf type="roughconductor"><string name="material" value="Al"/><float name="alpha" value="0.2"/></bsdf></bsdf>
    <bsdf type="grating"><float name="pitch" value="2.5"/><float name="height" value="0.15"/><integer name="lobeCount" value="4"/><bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf></bsdf>
    <bsdf type="grating"><float name="pitch" value="0.9"/><float name="height" value="0.25"/><string name="gratingType" value="radial"/><float name="lobesSamplingWeight" value="0.6"/><bsdf type="conductor"><string name="material" value="Au"/><float name="q" value="0.03"/><float name="sigma2" value="0.05"/></bsdf></bsdf>
</scene>
