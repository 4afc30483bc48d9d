<?xml version="1.0" encoding="utf-8"?>
<!-- plt demo: a few diffuse shapes on a ground plane under Mitsuba 0.6's sunsky (Hosek–Wilkie sky,
     Preetham sun) on the emitter's default day, Tokyo 2010-07-10, at 16:30 local time.
     y is up, x east, -z north; the camera looks north, so the low western sun casts shadows to the
     right. Radiance is in physical units (W m^-2 sr^-1 nm^-1); $scale brings it to display range. -->
<scene version="0.6.0">
	<default name="res" value="128"/>
	<default name="spp" value="64"/>
	<default name="scale" value="2.5"/>
	<default name="hour" value="16.5"/>

	<integrator type="path">
		<integer name="maxDepth" value="6"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 2.2, 7.5" target="0, 0.6, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="$spp"/>
		</sampler>
		<film type="ldrfilm">
			<integer name="width" value="$res"/>
			<integer name="height" value="$res"/>
			<boolean name="banner" value="false"/>
			<rfilter type="gaussian"/>
		</film>
	</sensor>

	<emitter type="sunsky">
		<float name="hour" value="$hour"/>
		<float name="turbidity" value="3"/>
		<float name="scale" value="$scale"/>
		<float name="sunRadiusScale" value="2"/>
	</emitter>

	<!-- the ground: a 4 km square at y = 0 facing up (large, so that it reaches the horizon) -->
	<shape type="rectangle">
		<transform name="toWorld">
			<scale value="2000"/>
			<rotate x="1" angle="-90"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.45, 0.42, 0.38"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="-1.4" y="0.8" z="0"/>
		<float name="radius" value="0.8"/>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.75, 0.2, 0.15"/>
		</bsdf>
	</shape>

	<shape type="cube">
		<transform name="toWorld">
			<scale value="0.6"/>
			<rotate y="1" angle="30"/>
			<translate x="0.7" y="0.6" z="-1.2"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.2, 0.45, 0.75"/>
		</bsdf>
	</shape>

	<bsdf type="diffuse" id="yellow">
		<rgb name="reflectance" value="0.8, 0.75, 0.3"/>
	</bsdf>
	<!-- a cylinder (open, as in Mitsuba) with a disk on top -->
	<shape type="cylinder">
		<point name="p0" x="1.6" y="0" z="1.0"/>
		<point name="p1" x="1.6" y="1.6" z="1.0"/>
		<float name="radius" value="0.35"/>
		<ref id="yellow"/>
	</shape>
	<shape type="disk">
		<transform name="toWorld">
			<scale value="0.35"/>
			<rotate x="1" angle="-90"/>
			<translate x="1.6" y="1.6" z="1.0"/>
		</transform>
		<ref id="yellow"/>
	</shape>
</scene>
