<?xml version="1.0" encoding="utf-8"?>
<!-- plt's glTF demo: three tiles of tiles.gltf with the file's own materials (no <bsdf> in the
     shape): rough gold, a rough steel under a 420 nm KHR_materials_iridescence film (imported as
     thinfilm), and a double-sided red plastic; leaning towards the camera and an area light above a grey floor,
     under a constant sky. -D res=N -D spp=N -D integrator=bdpt_plt for the coherence-aware film. CC0. -->
<scene version="0.6.0">
	<default name="res" value="128"/>
	<default name="spp" value="64"/>
	<default name="integrator" value="path"/>
	<integrator type="$integrator">
		<integer name="maxDepth" value="6"/>
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="50"/>
		<transform name="toWorld">
			<lookAt origin="0, -2.6, 1.6" target="0, 0, 0.6" up="0, 0, 1"/>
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
		<spectrum name="radiance" value="0.3"/>
	</emitter>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="0.8" y="0.8"/>
			<rotate x="1" angle="180"/>
			<translate x="0" y="-1.2" z="3"/>
		</transform>
		<emitter type="area">
			<spectrum name="radiance" value="8"/>
		</emitter>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale value="4"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.4, 0.4, 0.4"/>
		</bsdf>
	</shape>
	<shape type="gltf">
		<string name="filename" value="tiles.gltf"/>
		<transform name="toWorld">
			<rotate x="1" angle="65"/>
			<translate z="0.6"/>
		</transform>
	</shape>
</scene>
