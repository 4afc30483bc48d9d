<?xml version="1.0" encoding="utf-8"?>
<!-- plt's material preview: one sphere per classical BSDF family on a checkerboard floor, lit by a
     constant sky and one area light. Rows from the back: diffuse, roughdiffuse, conductor (Au),
     roughconductor (Cu, GGX); dielectric, roughdielectric, thindielectric, plastic; roughplastic,
     roughcoating over rough silver, phong, anisotropic ward. -D res=N -D spp=N. CC0. -->
<scene version="0.6.0">
	<default name="res" value="128"/>
	<default name="spp" value="64"/>
	<integrator type="path">
		<integer name="maxDepth" value="12"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="38"/>
		<transform name="toWorld">
			<lookAt origin="0, -6.5, 4.2" target="0, 0, 0.25" up="0, 0, 1"/>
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
	<emitter type="constant">
		<spectrum name="radiance" value="0.25"/>
	</emitter>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="1.2" y="1.2"/>
			<rotate x="1" angle="180"/>
			<translate x="1.5" y="-1" z="4.5"/>
		</transform>
		<emitter type="area">
			<spectrum name="radiance" value="6"/>
		</emitter>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="6" y="6"/>
		</transform>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.7"/>
				<rgb name="color1" value="0.25"/>
				<float name="uscale" value="6"/>
				<float name="vscale" value="6"/>
			</texture>
		</bsdf>
	</shape>
	<!-- diffuse -->
	<shape type="sphere">
		<point name="center" x="-1.5" y="1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="diffuse"><srgb name="reflectance" value="#d9772b"/></bsdf>
	</shape>
	<!-- roughdiffuse -->
	<shape type="sphere">
		<point name="center" x="-0.5" y="1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="roughdiffuse"><srgb name="reflectance" value="#3f7fbf"/><float name="alpha" value="0.8"/></bsdf>
	</shape>
	<!-- conductor -->
	<shape type="sphere">
		<point name="center" x="0.5" y="1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="conductor"><string name="material" value="Au"/></bsdf>
	</shape>
	<!-- roughconductor -->
	<shape type="sphere">
		<point name="center" x="1.5" y="1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="roughconductor"><string name="material" value="Cu"/><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/></bsdf>
	</shape>
	<!-- dielectric -->
	<shape type="sphere">
		<point name="center" x="-1.5" y="0.0" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="dielectric"><string name="intIOR" value="bk7"/></bsdf>
	</shape>
	<!-- roughdielectric -->
	<shape type="sphere">
		<point name="center" x="-0.5" y="0.0" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="roughdielectric"><float name="alpha" value="0.15"/><float name="intIOR" value="1.5"/></bsdf>
	</shape>
	<!-- thindielectric -->
	<shape type="sphere">
		<point name="center" x="0.5" y="0.0" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="thindielectric"><float name="intIOR" value="1.5"/></bsdf>
	</shape>
	<!-- plastic -->
	<shape type="sphere">
		<point name="center" x="1.5" y="0.0" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="plastic"><srgb name="diffuseReflectance" value="#8a1f1f"/></bsdf>
	</shape>
	<!-- roughplastic -->
	<shape type="sphere">
		<point name="center" x="-1.5" y="-1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="roughplastic"><string name="distribution" value="beckmann"/><float name="alpha" value="0.2"/><srgb name="diffuseReflectance" value="#2f8a3a"/></bsdf>
	</shape>
	<!-- roughcoating -->
	<shape type="sphere">
		<point name="center" x="-0.5" y="-1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="roughcoating"><float name="alpha" value="0.05"/><rgb name="sigmaA" value="0.1, 0.3, 0.6"/><bsdf type="roughconductor"><string name="material" value="Ag"/><float name="alpha" value="0.3"/></bsdf></bsdf>
	</shape>
	<!-- phong -->
	<shape type="sphere">
		<point name="center" x="0.5" y="-1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="phong"><float name="exponent" value="60"/><srgb name="diffuseReflectance" value="#5a4a8a"/><float name="specularReflectance" value="0.3"/></bsdf>
	</shape>
	<!-- ward -->
	<shape type="sphere">
		<point name="center" x="1.5" y="-1.2" z="0.45"/>
		<float name="radius" value="0.45"/>
		<bsdf type="ward"><float name="alphaU" value="0.05"/><float name="alphaV" value="0.4"/><srgb name="diffuseReflectance" value="#404040"/><float name="specularReflectance" value="0.4"/></bsdf>
	</shape>
</scene>
