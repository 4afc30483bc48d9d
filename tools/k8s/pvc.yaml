# The shared volume of a batch render and a pod to fill it (kubectl cp needs a running pod).
# The claim must be ReadWriteMany (NFS, CephFS, EFS, Filestore, ...) so that every task's pod
# mounts it at once: set storageClassName to such a class of your cluster.
#
#   kubectl apply -f tools/k8s/pvc.yaml
#   kubectl wait --for=condition=Ready pod/plt-data
#   kubectl exec plt-data -- mkdir -p /data/plt/bin /data/plt/tools /data/scene /data/out
#   kubectl cp target/release/plt plt-data:/data/plt/bin/plt
#   kubectl cp tools/batch plt-data:/data/plt/tools/batch
#   kubectl cp mitsuba_scenes/cornell-box/. plt-data:/data/scene
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: plt-data
spec:
  accessModes: [ReadWriteMany]
  # storageClassName: nfs-client   # PLACEHOLDER: a ReadWriteMany class of your cluster
  resources:
    requests:
      storage: 10Gi
---
apiVersion: v1
kind: Pod
metadata:
  name: plt-data
spec:
  containers:
    - name: shell
      image: debian:bookworm-slim
      command: ["sleep", "infinity"]
      volumeMounts:
        - {name: data, mountPath: /data}
  volumes:
    - name: data
      persistentVolumeClaim: {claimName: plt-data}
